// Steps (2)-(5) of the seed paper's hole filling (section V, Fig. 6): the initial point, the
// two sets of vertex couples, the candidate points that divide each couple's segment into
// k = ceil(l_ij / l) parts (equation 5, l the mean border edge length of equation 4), and the
// sphere rule that keeps a candidate only when no point of the growing new point set lies
// within l / 2 of it.
//
// Fig. 6 itself is not in the text; our reading of its two sets of couples, for the border
// a_0 .. a_{m-1} numbered from the initial point a_0, is
//   set 1: (a_i, a_{m-i}),   i = 1, 2, ...   (segments across the hole, symmetric about a_0)
//   set 2: (a_i, a_{m-1-i}), i = 0, 1, ...   (the same shifted by one: the diagonals between)
// Beyond the paper (which assumes a convex contour): a candidate whose projection onto the
// border's fitted plane falls outside the projected border is dropped, so that couples of a
// non-convex contour that cross outside the hole add no points there.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "repair/couple_curve.h"

namespace lithoscan::repair {

// Least-squares plane of a point set (principal axes): n is the axis of least spread,
// u x v = n.
struct FittedPlane {
    Eigen::Vector3f centre{0, 0, 0}, normal{0, 0, 1}, u{1, 0, 0}, v{0, 1, 0};
    float rms = 0;  // root mean square distance of the points to the plane

    Eigen::Vector2f project(const Eigen::Vector3f& p) const { return {(p - centre).dot(u), (p - centre).dot(v)}; }
};
FittedPlane fitPlane(std::span<const Eigen::Vector3f> points);

// Step (2): the border vertex farthest from the mass centre of the border vertices.
std::size_t initialPoint(std::span<const Eigen::Vector3f> loop);

// Step (3): the two sets of couples of Fig. 6 as indices into the loop (see above); pairs of
// neighbours on the loop are left out (their segment is a border edge).
std::vector<std::pair<std::uint32_t, std::uint32_t>> vertexCouples(std::size_t loopSize, std::size_t initial);

struct CouplingOptions {
    float sphereRadius = 0.5f;  // the sphere rule's radius in units of l (the paper: l / 2)
    bool insideOnly = true;     // drop candidates outside the projected border (non-convex holes)
    CoupleCurveOptions curve;   // candidates on curves that follow the border's tangent planes
};

struct CouplingResult {
    std::size_t initial = 0;         // index of a_0 in the loop
    float meanEdgeLength = 0;        // l
    std::size_t couples = 0, candidates = 0, outside = 0;
    std::vector<Eigen::Vector3f> newPoints;  // the accepted candidates, in the order found
};

// Steps (2)-(5) for one border loop (positions in order). With the surface's normals at the
// loop's vertices (unit or zero), step (4)'s candidates divide the couple curves of
// couple_curve.h instead of the straight segments (beyond the paper); without them, or with
// options.curve.follow off, the paper's segments.
CouplingResult couplePoints(std::span<const Eigen::Vector3f> loop, const CouplingOptions& options = {},
                            std::span<const Eigen::Vector3f> normals = {});

}  // namespace lithoscan::repair
