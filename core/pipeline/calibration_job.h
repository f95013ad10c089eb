// The calibration job (seed paper section II-B; issues 5 and 15): a scanned calibration
// artifact (spheres of known size and place) turned into the four heads' corrections, stored
// as calibration.json in the session folder, where the board pipeline finds it. The CLI's demo
// and `calibrate`, and the desktop application's "Calibrate", all run this.
#pragma once

#include <filesystem>
#include <string>

#include "base/progress.h"
#include "processing/head_calibration.h"

namespace lithoscan::pipeline {

// Calibrates the heads of `sessionDir` (a scan of the spheres) against the target in
// `targetFile` and, when every head calibrated, writes sessionDir/calibration.json. Throws
// IoError when the session or the target cannot be read.
proc::CalibrationResult calibrateSession(const std::filesystem::path& sessionDir, const std::filesystem::path& targetFile,
                                         const Progress& progress = {});

// One line per head for people: "head A: 5 spheres, residual 0.412 -> 0.0213 mm rms; ..." or
// "head A: FAILED: ...".
std::string describeHead(const proc::HeadCalibrationResult& head);

}  // namespace lithoscan::pipeline
