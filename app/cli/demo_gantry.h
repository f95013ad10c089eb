// The gantry part of `lithoscan-cli demo`: lithoscan-gantry-sim started as a child process, and
// scan sessions run on it (core/acquisition/scan_session.h), as a curator's would be on the
// real gantry.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "acquisition/scan_plan.h"
#include "base/child_process.h"
#include "geometry/point_cloud.h"
#include "synthetic/board_scene.h"

namespace lithoscan::cli {

// The simulator, started with `args` (its two pty links and its log in `workDir`, named after
// `name`), stopped when this goes away. Throws Error when
// lithoscan-gantry-sim is neither beside lithoscan-cli nor in LITHOSCAN_GANTRY_SIM, or when it
// does not come up.
class SimulatedGantry {
public:
    SimulatedGantry(const std::filesystem::path& workDir, const std::string& name, std::vector<std::string> args);

    std::string motion() const { return motion_.string(); }
    std::string sensors() const { return sensors_.string(); }

private:
    static std::vector<std::string> argv(std::vector<std::string> args, const std::filesystem::path& motion,
                                         const std::filesystem::path& sensors);
    std::filesystem::path motion_, sensors_;
    ChildProcess child_;
};

// Scans `region` at `pitch` (mm) into the session folder `sessionDir` (replacing an earlier one),
// printing a line per scanned line under `what`; returns the points with the hub's factory
// calibration. Throws Error when the scan fails.
PointCloud scanOnGantry(const SimulatedGantry& gantry, const acq::ScanRegion& region, double pitch,
                        const std::filesystem::path& sessionDir, const std::string& what);

// The part of the board that the scene's tools lie on, with a margin (mm), clipped to the board.
acq::ScanRegion regionAround(const synth::BoardScene& scene, double margin);

}  // namespace lithoscan::cli
