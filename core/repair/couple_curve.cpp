#include "repair/couple_curve.h"

#include <cmath>

#include <Eigen/Geometry>

namespace lithoscan {

CoupleCurve::CoupleCurve(const Eigen::Vector3f& a, const Eigen::Vector3f& na, const Eigen::Vector3f& b,
                         const Eigen::Vector3f& nb, const Eigen::Vector3f& mean, const CoupleCurveOptions& o)
    : a_(a), b_(b), ta_(b - a), tb_(b - a) {
    if (!o.follow) return;
    const Eigen::Vector3f d = b - a;
    const float length = d.norm();
    if (!(length > 0) || na.squaredNorm() < 0.25f || nb.squaredNorm() < 0.25f) return;
    const float cosMax = std::cos(o.maxDegrees * 3.14159265f / 180.f);
    const float sinMax = std::sin(o.maxDegrees * 3.14159265f / 180.f);
    const Eigen::Vector3f dir = d / length;
    float offA = 0, offB = 0;
    auto tangent = [&](const Eigen::Vector3f& n, Eigen::Vector3f& t, float& off) {
        // An end whose normal is far from the loop's (a crease, a fan of two faces) or a
        // segment that leaves the tangent plane steeply: the straight segment.
        const Eigen::Vector3f u = n.normalized();
        if (u.dot(mean) < cosMax) return false;
        off = dir.dot(u);
        if (std::abs(off) > sinMax) return false;
        t = (dir - off * u).normalized() * length;
        return true;
    };
    if (!tangent(na, ta_, offA) || !tangent(nb, tb_, offB)) {
        ta_ = tb_ = d;
        return;
    }
    // The segment in both tangent planes: the curve is the segment, exactly.
    straight_ = std::abs(offA) < 1e-5f && std::abs(offB) < 1e-5f;
}

void smoothLoopNormals(std::span<const Eigen::Vector3f> normals, const Eigen::Vector3f& mean,
                       std::span<Eigen::Vector3f> out) {
    const std::size_t m = normals.size();
    for (std::size_t i = 0; i < m; ++i) {
        if (normals[i].squaredNorm() == 0) {
            out[i] = Eigen::Vector3f::Zero();
            continue;
        }
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        for (std::size_t k = 0; k < 5 && k < m; ++k) {
            const Eigen::Vector3f& n = normals[(i + m + k - 2) % m];
            if (n.dot(mean) > 0) sum += n;  // not the other face's, across a crease
        }
        out[i] = sum.squaredNorm() > 0 ? sum.normalized() : Eigen::Vector3f::Zero();
    }
}

}  // namespace lithoscan
