// Where the candidates of step (4) of the seed paper's hole filling (section V, equation 5)
// lie on a couple's segment. The paper divides the straight segment (a_i, a_j) into k equal
// parts, so the new points lie in the flat cap spanned by the border: C0, and as far from a
// curved surface as the cap's sagitta (on the bench's pot fragment, p95 0.39 mm and max
// 0.93 mm, more than two spacings). Beyond the paper: the k - 1 points divide a cubic Hermite
// curve between a_i and a_j whose tangent at each end is the segment turned into the
// surface's tangent plane there (the border's normal), as long as the tangents of the cubic
// Bezier circle: the segment's length over cos^2(phi / 2), 2 phi the turn between the two
// tangents (the segment's length for a small turn). On a sphere the curve then stays on the
// great circle through the ends to within 3e-4 R for a quarter turn, where the segment's middle
// lies L^2 / (8 R) below it (L the segment's length), so the candidates follow the surface as
// the border's tangent planes say it runs; on a plane the tangents are the segment and the
// curve is the paper's segment. (With the segment's length as the magnitude, the curve sagged
// R sin^2(phi) / 2 midway: 0.13 mm on a 3 mm round turning 90 degrees, Fig. 9's pot.) Where the normals are not to be trusted (an end on a
// sharp crease, whose fan mixes two faces; a new point without faces; a segment that leaves
// the tangent plane steeply) the paper's straight segment is kept.
#pragma once

#include <span>

#include <Eigen/Core>

namespace lithoscan::repair {

// The cubic Hermite curve from p (tangent tp) to q (tangent tq) at s in [0, 1]: the couple
// curves below and the crease carried across a hole (hole_crease.cpp).
inline Eigen::Vector3f cubicHermite(const Eigen::Vector3f& p, const Eigen::Vector3f& tp, const Eigen::Vector3f& q,
                                    const Eigen::Vector3f& tq, float s) noexcept {
    const float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * p + (s3 - 2 * s2 + s) * tp + (-2 * s3 + 3 * s2) * q + (s3 - s2) * tq;
}

struct CoupleCurveOptions {
    bool follow = true;        // false: the paper's straight segments
    float maxDegrees = 60.f;   // an end's normal at most this far from the loop's mean normal,
                               // and the segment at most this steep against its tangent plane
    float maxFanDegrees = 30.f;  // a border normal is trusted where every face about the vertex
                                 // turns less than this from it (not on a crease)
};

// The curve between a and b for normals na and nb (unit or zero, oriented like the surface)
// and the loop's mean normal `mean` (unit, oriented likewise). straight() when the normals
// are not trusted.
class CoupleCurve {
public:
    CoupleCurve(const Eigen::Vector3f& a, const Eigen::Vector3f& na, const Eigen::Vector3f& b, const Eigen::Vector3f& nb,
                const Eigen::Vector3f& mean, const CoupleCurveOptions& options = {});
    bool straight() const noexcept { return straight_; }
    // s in [0, 1]: a at 0, b at 1.
    Eigen::Vector3f at(float s) const noexcept {
        if (straight_) return a_ + s * (b_ - a_);
        return cubicHermite(a_, ta_, b_, tb_, s);
    }

private:
    Eigen::Vector3f a_, b_, ta_, tb_;
    bool straight_ = true;
};

// Border normals along a loop for the curves: each vertex's normal averaged with its two
// neighbours' on either side along the loop (a scan's noise turns single fan normals by a few
// degrees, which a curve across a large hole would carry far); neighbours that face away
// from `mean` (the other side of a crease) are left out; zero where the vertex's own normal
// is zero.
void smoothLoopNormals(std::span<const Eigen::Vector3f> normals, const Eigen::Vector3f& mean,
                       std::span<Eigen::Vector3f> out);

}  // namespace lithoscan::repair
