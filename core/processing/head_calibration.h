// Head calibration (issue 6; seed paper section III: the four heads' point clouds "can be
// registered" because they share the board's frame): every head scans a calibration artifact
// of spheres whose centres and radii are known in the board frame; each head's spheres are
// fitted robustly (sphere_fit.h: RANSAC, then least squares); the head's correction is solved
// from the fitted centres by Umeyama's method (Umeyama 1991, rigid, no scale) when it sees
// three or more spheres, else by their mean offset; it is then refined by point-to-plane ICP
// against the spheres' surfaces (Chen and Medioni 1992) in the head's own parameters.
//
// Why the head's parameters and not a rigid motion of its cloud: a point is
// p = (X, Y, 0) + origin + u * lateral + r * laser with the carriage (X, Y) moving along the
// board's axes, so a turned head shears its cloud across the board (its error grows with X);
// no rigid motion of the cloud undoes that, while the corrected origin and axes do, everywhere.
// The ICP's unknowns are the origin (3) and a rotation of the axes about the head (3); each
// point's residual is its distance to its sphere's tangent plane, linearised in both.
//
// The range offset of heads under the glass (refraction, docs/protocol.md section 6) is a shift
// along the laser for every range, so it is folded into the origin: the calibrated origin is
// the true origin plus offset * laser. The result is stored with the session (calibration.json)
// and used by board_points.h from then on.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "acquisition/head_model.h"
#include "base/progress.h"
#include "processing/board_points.h"
#include "processing/sphere_fit.h"

namespace lithoscan::proc {

inline constexpr const char* kCalibrationFile = "calibration.json";

// The calibration artifact: spheres with known centres and radii, board frame (mm).
struct CalibrationTarget {
    std::vector<Sphere> spheres;
};

// JSON {"format": "lithoscan-calibration-target", "spheres": [{"centre": [x, y, z], "radius": r}]};
// the simulator's truth file (lithoscan-gantry-truth, with calibration_spheres) is accepted too.
CalibrationTarget readCalibrationTarget(const std::filesystem::path& path);
void writeCalibrationTarget(const std::filesystem::path& path, const CalibrationTarget& target);

struct CalibrationOptions {
    double searchMargin = 6.0;        // mm around a known sphere where its points are looked for (covers
                                      // the factory calibration's errors and the glass's range offset)
    SphereFitOptions fit;             // the radius is fixed to the target's
    std::size_t minSpherePoints = 100;  // a sphere seen by fewer inliers does not count
    int maxIterations = 30;           // ICP rounds
    double inlierDistance = 0.1;      // mm from the surface: farther points are left out of a round
    double huber = 0.03;              // mm: Huber weight's corner
};

struct SphereObservation {
    int sphere = 0;                   // index into the target
    std::size_t points = 0;           // inliers
    Eigen::Vector3d fittedBefore = Eigen::Vector3d::Zero();  // centre fitted with the reported calibration
    Eigen::Vector3d fittedAfter = Eigen::Vector3d::Zero();   // ... with the calibrated one
    double errorBefore = 0, errorAfter = 0;                  // mm, fitted centre to the known centre
};

struct HeadCalibrationResult {
    Head head = Head::A;
    acq::HeadCalibration reported, calibrated;
    std::vector<SphereObservation> spheres;
    std::size_t points = 0;           // used in the last ICP round
    double rmsBefore = 0, rmsAfter = 0, p95After = 0;  // mm, points to their sphere's surface
    double originChange = 0;          // mm, |calibrated origin - reported origin|
    double rotationChangeDegrees = 0;
    std::string start;                // "umeyama", "translation" or "none"
    int iterations = 0;
    bool ok = false;
    std::string message;              // why not, when !ok
};

struct CalibrationResult {
    std::array<HeadCalibrationResult, kHeadCount> heads;
    double seconds = 0;
    bool ok() const;
    HeadCalibrations calibrations() const;  // the reported calibration where a head failed
};

// Throws InvalidArgument for a target without spheres.
CalibrationResult calibrateHeads(const BoardSamples& samples, const HeadCalibrations& reported,
                                 const CalibrationTarget& target, const CalibrationOptions& options = {},
                                 const Progress& progress = {});

// A head's outcome and residuals as JSON fields, the part that calibration.json and
// `lithoscan-cli calibrate --json` both report (each adds its own records).
nlohmann::json residualsJson(const HeadCalibrationResult& head);

// calibration.json: the calibrated records, the residuals and the target.
void writeCalibration(const std::filesystem::path& path, const CalibrationResult& result, const CalibrationTarget& target);
HeadCalibrations readCalibration(const std::filesystem::path& path);

}  // namespace lithoscan::proc
