// lithoscan-cli: the headless face of Lithoscan. Exit 0 on success, 1 on a runtime error,
// 2 on a usage error; messages go to stderr.
#include <iostream>
#include <string>
#include <vector>

#include "base/allocator.h"
#include "base/error.h"
#include "cli/command.h"

#ifndef LITHOSCAN_VERSION
#define LITHOSCAN_VERSION "unknown"
#endif

int main(int argc, char** argv) {
    using namespace lithoscan;
    configureProcessMemory(argv);
    CLI::App app{"lithoscan-cli: scan, reconstruct and measure stone tools without a window"};
    app.name("lithoscan-cli");
    app.set_version_flag("--version", std::string("lithoscan-cli ") + LITHOSCAN_VERSION);
    app.require_subcommand(1);

    cli::addConvertCommand(app);
    cli::addStatsCommand(app);
    cli::addSynthCommand(app);
    cli::addSynthBoardCommand(app);
    cli::addReconstructCommand(app);
    cli::addFillHolesCommand(app);
    cli::addDemoCommand(app);
    cli::addPortsCommand(app);
    cli::addScanCommand(app);
    cli::addCalibrateCommand(app);
    cli::addProcessCommand(app);
    cli::addCatalogueCommand(app);

    // `help` and `help COMMAND` print the same text as --help.
    std::vector<std::string> helpTopic;
    CLI::App* help = app.add_subcommand("help", "Show help for lithoscan-cli or one of its commands");
    help->add_option("command", helpTopic, "The command to explain");
    help->callback([&] {
        if (helpTopic.empty()) {
            std::cout << app.help();
            return;
        }
        for (CLI::App* sub : app.get_subcommands({})) {
            if (sub->get_name() == helpTopic.front()) {
                std::cout << sub->help();
                return;
            }
        }
        throw CLI::ValidationError("help", "no command named '" + helpTopic.front() + "'");
    });

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "lithoscan-cli: " << e.what() << "\n(see lithoscan-cli --help)\n";
        return 2;
    } catch (const cli::ExitCode& e) {
        return e.code;
    } catch (const Cancelled&) {
        std::cerr << "lithoscan-cli: cancelled\n";
        return 1;
    } catch (const Error& e) {
        std::cerr << "lithoscan-cli: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        // Not one of ours: still a runtime failure, reported rather than hidden.
        std::cerr << "lithoscan-cli: internal error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
