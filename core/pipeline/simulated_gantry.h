// The demo gantry of `lithoscan-cli demo` and of the desktop application's "Demo gantry":
// lithoscan-gantry-sim started as a child process, and scan sessions run on it
// (core/acquisition/scan_session.h), as a curator's would be on the real gantry. Also the demo's
// set-up: the calibration artifact of five spheres and the board of synthetic tools.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "acquisition/scan_plan.h"
#include "base/child_process.h"
#include "geometry/point_cloud.h"
#include "synthetic/board_scene.h"

namespace lithoscan::pipeline {

// The simulator, started with `args` (its two pty links and its log in `workDir`, named after
// `name`), stopped when this goes away. Throws Error when
// lithoscan-gantry-sim is neither beside the running program nor in LITHOSCAN_GANTRY_SIM, or
// when it does not come up.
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
// calling onLine(lines done, lines in all) as lines finish; returns the points with the hub's
// factory calibration. Throws Error when the scan fails.
PointCloud scanOnGantry(const SimulatedGantry& gantry, const acq::ScanRegion& region, double pitch,
                        const std::filesystem::path& sessionDir, const std::function<void(int, int)>& onLine = {});

// The demo's calibration artifact: spheres on stand-offs of different heights, so that the
// heads' errors along z show, and the part of the board they are scanned in.
extern const std::vector<std::string> kDemoSpheres;  // "x,y" or "x,y,stand-off" in mm
extern const acq::ScanRegion kDemoSphereRegion;
// The simulator's arguments for the calibration spheres, with its truth (the target the heads
// are calibrated against) written to `truthFile`.
std::vector<std::string> demoSphereArgs(const std::filesystem::path& truthFile);

// The part of the board that the scene's tools lie on, with a margin (mm), clipped to the board.
acq::ScanRegion regionAround(const synth::BoardScene& scene, double margin);

}  // namespace lithoscan::pipeline
