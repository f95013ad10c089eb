// The calibration job (calibration_job.h).
#include "pipeline/calibration_job.h"

#include <iomanip>
#include <sstream>

#include "processing/board_points.h"

namespace lithoscan::pipeline {

proc::CalibrationResult calibrateSession(const std::filesystem::path& sessionDir, const std::filesystem::path& targetFile,
                                         const Progress& progress) {
    progress.report(0, "reading the calibration scan");
    proc::SessionInfo info;
    const proc::BoardSamples samples = proc::sessionSamples(sessionDir, &info);
    const proc::CalibrationTarget target = proc::readCalibrationTarget(targetFile);
    progress.throwIfCancelled();
    proc::CalibrationResult r = proc::calibrateHeads(samples, info.factory(), target, {}, progress.sub(0.1, 1.0));
    if (r.ok()) proc::writeCalibration(sessionDir / proc::kCalibrationFile, r, target);
    return r;
}

std::string describeHead(const proc::HeadCalibrationResult& h) {
    std::ostringstream s;
    s << "head " << headLetter(h.head) << ": ";
    if (!h.ok) {
        s << "FAILED: " << h.message;
        return s.str();
    }
    s << h.spheres.size() << " spheres, residual " << std::fixed << std::setprecision(3) << h.rmsBefore << " -> "
      << std::setprecision(4) << h.rmsAfter << " mm rms; head corrected by " << std::setprecision(3) << h.originChange
      << " mm and " << h.rotationChangeDegrees << " deg";
    return s.str();
}

}  // namespace lithoscan::pipeline
