// Geometry of the gantry's four laser heads (docs/protocol.md section 6; seed paper section III,
// Fig. 1): where each head sits relative to the carriage, where its laser points, where its
// camera looks from, and how a PROFILE becomes points on the board with a calibration.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "acquisition/hub_protocol.h"
#include "geometry/head.h"
#include "geometry/point_cloud.h"

namespace lithoscan::acq {

inline constexpr double kHeadStandoff = 100.0;          // mm from origin to the glass top along the laser
inline constexpr double kCameraAngleDegrees = 25.0;     // between laser and camera
inline constexpr std::uint16_t kNativePoints = 640;
inline constexpr std::uint16_t kNativeSpacingUm = 100;
inline constexpr float kRangeMin = 40.0f, kRangeMax = 160.0f;
inline constexpr double kRangeUnit = 0.01;              // mm per PROFILE range unit

// A head's pose relative to the carriage position (X, Y, 0), board axes.
struct HeadGeometry {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    Eigen::Vector3d laser = Eigen::Vector3d::UnitZ();    // ranges grow along it
    Eigen::Vector3d lateral = Eigen::Vector3d::UnitY();  // along the laser line
    Eigen::Vector3d camera = Eigen::Vector3d::UnitZ();   // from a lit point towards the camera
};

HeadGeometry nominalHeadGeometry(Head h);
// The nominal calibration record a hub reports before any factory correction.
HeadCalibration nominalCalibration(Head h);
// The geometry a calibration record describes (origin from `offset`, axes rotated by `rotation`).
HeadGeometry geometryFromCalibration(const HeadCalibration& c);

// The part of a laser line that a profile keeps, as offsets across the scan lines (board y, mm)
// from the line's centre at the sample's own height: offset = u * acrossPerLateral for the
// sample at lateral coordinate u. Neighbouring scan lines overlap (scan_plan.h), so each head
// sees the strip between them twice; cutting both lines at the strip's middle keeps every
// surface point once (board_points.cpp).
struct LateralBand {
    double acrossPerLateral = 1.0;  // see acrossPerLateral()
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    bool keeps(double u) const {
        const double s = u * acrossPerLateral;
        return s > lo && s <= hi;
    }
};
// How far across the lines (board y) a sample moves per mm of lateral coordinate, measured on
// the plane of constant height (so that a tilted laser does not move the cut with the height):
// lateral.y - lateral.z * laser.y / laser.z.
double acrossPerLateral(const HeadGeometry& g);

// Points of one profile: `spacing` mm between samples, `carriage` the encoder position.
// Appends one point per non-zero range inside `band` to `out` (with the head id when `out` has
// heads on).
void profileToPoints(const ProfileMessage& p, const HeadGeometry& g, double spacingMm, PointCloud& out,
                     const LateralBand& band = {});

// Lateral coordinate of sample i of a profile of `total` samples.
inline double lateralOf(int i, int total, double spacingMm) { return (i - (total - 1) * 0.5) * spacingMm; }

}  // namespace lithoscan::acq
