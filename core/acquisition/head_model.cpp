#include "acquisition/head_model.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace lithoscan::acq {

namespace {
constexpr double deg(double d) { return d * std::numbers::pi / 180.0; }
}  // namespace

HeadGeometry nominalHeadGeometry(Head h) {
    const double s = std::sin(deg(kHeadTiltDegrees)), c = std::cos(deg(kHeadTiltDegrees));
    const double cs = std::sin(deg(kHeadTiltDegrees - kCameraAngleDegrees)),
                 cc = std::cos(deg(kHeadTiltDegrees - kCameraAngleDegrees));
    HeadGeometry g;
    switch (h) {
        case Head::A: g.laser = {-s, 0, -c}; g.camera = {cs, 0, cc}; break;
        case Head::B: g.laser = {s, 0, -c}; g.camera = {-cs, 0, cc}; break;
        case Head::C: g.laser = {-s, 0, c}; g.camera = {cs, 0, -cc}; break;
        case Head::D: g.laser = {s, 0, c}; g.camera = {-cs, 0, -cc}; break;
        default: break;
    }
    g.origin = -kHeadStandoff * g.laser;
    g.lateral = Eigen::Vector3d::UnitY();
    return g;
}

HeadCalibration nominalCalibration(Head h) {
    const auto g = nominalHeadGeometry(h);
    HeadCalibration c;
    c.head = static_cast<std::uint8_t>(h);
    c.flags = (h == Head::C || h == Head::D) ? 1 : 0;
    c.nativePoints = kNativePoints;
    c.nativeSpacingUm = kNativeSpacingUm;
    for (int i = 0; i < 3; ++i) c.offset[i] = static_cast<float>(g.origin[i]);
    c.rangeMin = kRangeMin;
    c.rangeMax = kRangeMax;
    return c;
}

HeadGeometry geometryFromCalibration(const HeadCalibration& c) {
    HeadGeometry g = nominalHeadGeometry(headFromIndex(c.head));
    const Eigen::Vector3d rv(c.rotation[0], c.rotation[1], c.rotation[2]);
    const double angle = rv.norm();
    if (angle > 0) {
        const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, rv / angle).toRotationMatrix();
        g.laser = R * g.laser;
        g.lateral = R * g.lateral;
        g.camera = R * g.camera;
    }
    g.origin = Eigen::Vector3d(c.offset[0], c.offset[1], c.offset[2]);
    return g;
}

double acrossPerLateral(const HeadGeometry& g) {
    if (std::abs(g.laser.z()) < 1e-9) return g.lateral.y();
    return g.lateral.y() - g.lateral.z() * g.laser.y() / g.laser.z();
}

void profileToPoints(const ProfileMessage& p, const HeadGeometry& g, double spacingMm, PointCloud& out, const LateralBand& band) {
    const Eigen::Vector3d base = Eigen::Vector3d(p.encoderXUm * 1e-3, p.encoderYUm * 1e-3, 0) + g.origin;
    for (std::size_t j = 0; j < p.ranges.size(); ++j) {
        if (p.ranges[j] == 0) continue;
        const int i = p.first + static_cast<int>(j);
        const double u = lateralOf(i, p.total, spacingMm);
        if (!band.keeps(u)) continue;
        const Eigen::Vector3d q = base + u * g.lateral + (p.ranges[j] * kRangeUnit) * g.laser;
        out.addPoint(q.cast<float>());
        if (out.hasHeads()) out.setHead(out.size() - 1, headFromIndex(p.head));
    }
}

}  // namespace lithoscan::acq
