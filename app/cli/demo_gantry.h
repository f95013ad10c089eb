// The gantry part of `lithoscan-cli demo` (issue 5): the scene scanned on lithoscan-gantry-sim.
#pragma once

#include <filesystem>

#include "synthetic/board_scene.h"

namespace lithoscan::cli {

// Scans the board region holding the scene's tools on a simulator started for it, and writes
// `out`/board-scan.ply and the session folder `out`/gantry-session. Returns false (after saying
// so) when the simulator is not installed beside lithoscan-cli; throws Error when the scan fails.
bool scanOnSimulatedGantry(const synth::BoardScene& scene, const std::filesystem::path& sceneFile,
                           const std::filesystem::path& out, double pitch);

}  // namespace lithoscan::cli
