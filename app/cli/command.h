// The subcommands of lithoscan-cli. Each add*Command registers one CLI11 subcommand whose
// callback does the work; failures are thrown as lithoscan::Error (exit 1), usage faults are
// CLI11's (exit 2), and a command that must end with another code throws ExitCode.
#pragma once

#include <CLI/CLI.hpp>

namespace lithoscan::cli {

struct ExitCode {
    int code;
};

void addConvertCommand(CLI::App& root);
void addStatsCommand(CLI::App& root);
void addSynthCommand(CLI::App& root);
void addSynthBoardCommand(CLI::App& root);
void addDemoCommand(CLI::App& root);
void addReconstructCommand(CLI::App& root);
void addFillHolesCommand(CLI::App& root);
void addPortsCommand(CLI::App& root);
void addScanCommand(CLI::App& root);
void addCalibrateCommand(CLI::App& root);
void addProcessCommand(CLI::App& root);
void addCatalogueCommand(CLI::App& root);

}  // namespace lithoscan::cli
