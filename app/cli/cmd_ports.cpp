// lithoscan-cli ports: the serial ports of this computer, for --motion and --sensors of `scan`.
#include <iostream>

#include "acquisition/transport.h"
#include "cli/command.h"

namespace lithoscan::cli {

void addPortsCommand(CLI::App& root) {
    CLI::App* cmd = root.add_subcommand("ports", "List the serial ports (for scan --motion and --sensors)");
    cmd->callback([] {
        const auto ports = acq::listSerialPorts();
        if (ports.empty()) {
            std::cout << "no serial ports found (pseudo-terminals, such as the gantry simulator's, are not listed: "
                         "give their paths directly)\n";
            return;
        }
        for (const auto& p : ports)
            std::cout << p.path << "\t" << p.transport << "\t" << (p.description.empty() ? "-" : p.description) << "\n";
    });
}

}  // namespace lithoscan::cli
