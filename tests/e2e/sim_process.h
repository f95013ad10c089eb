// Starts lithoscan-gantry-sim for an e2e test and stops it afterwards (base/child_process.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "base/child_process.h"

namespace lithoscan::test {

class SimProcess {
public:
    SimProcess(const std::filesystem::path& dir, const std::vector<std::string>& args)
        : motion_(dir / "motion"), sensors_(dir / "sensors"), child_(argv(args), dir / "sim.txt") {
        // The scene is built before the links appear; the simulator says "ready" then.
        child_.waitForLog("ready", 60);
    }

    bool ready() const { return child_.log().find("ready") != std::string::npos; }
    std::string log() const { return child_.log(); }
    // Waits up to `seconds` for `text` in the simulator's output (what it says when a client leaves).
    bool waitForLog(const std::string& text, double seconds) { return child_.waitForLog(text, seconds); }
    std::string motion() const { return motion_.string(); }
    std::string sensors() const { return sensors_.string(); }

private:
    std::vector<std::string> argv(const std::vector<std::string>& args) const {
        std::vector<std::string> all = {LITHOSCAN_GANTRY_SIM, "--motion-link", motion_.string(), "--sensors-link", sensors_.string()};
        all.insert(all.end(), args.begin(), args.end());
        return all;
    }

    std::filesystem::path motion_, sensors_;
    ChildProcess child_;
};

}  // namespace lithoscan::test
