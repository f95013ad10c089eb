#include "repair/couple_curve.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace lithoscan::repair {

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
    // Tangents of the chord's length make the curve sag where the surface turns much between
    // the ends: midway it lies R sin^2(phi) / 2 inside a circular arc (phi half the turn
    // between the end tangents; 0.13 mm for a 90-degree turn of a 3 mm round, the pot
    // fragment's break under Fig. 9's largest holes). Lengthened by 1 / cos^2(phi / 2), the
    // tangents are those of the cubic that meets the arc midway (4 R tan(phi / 2), the usual
    // Bezier circle: within 3e-4 R of a quarter circle); for a small turn they are the chord.
    const float cosTurn = std::clamp(ta_.dot(tb_) / (length * length), -1.f, 1.f);
    const float cosHalfPhi2 = 0.5f * (1.f + std::sqrt(0.5f * (1.f + cosTurn)));  // cos^2(phi/2), phi = turn / 2
    ta_ /= cosHalfPhi2;
    tb_ /= cosHalfPhi2;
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

}  // namespace lithoscan::repair
