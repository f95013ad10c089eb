// Holes that run across a sharp edge (beyond the seed paper, whose vertex coupling assumes a
// border that is near one plane): the border of such a hole is two arcs, one on each face of
// the edge, and couples from one arc to the other would run through the tool, laying a flat
// cap over the edge. Instead the crease is carried across the hole: its two ends are where
// the border passes from one face to the other, its direction at each end is the line where
// the two faces' tangent planes meet (the cross product of their normals), and a cubic Hermite
// curve between the ends with those tangents gives the crease's points, at the border's mean
// edge length. The hole is then two holes, each near one plane, filled as any other; the
// crease points stay where they are during smoothing and fairing, so the edge stays sharp.
// A border that runs along the edge (a hole that reaches a margin without crossing it) is no
// such hole: there the curve would run along the border, and no crease is made.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace lithoscan::repair {

struct CreaseOptions {
    float minDegrees = 60.f;        // the two arcs' mean normals at least this far apart
    float coherence = 0.85f;        // mean cosine of each arc's normals to the arc's mean, at least
    std::size_t maxLoopSize = 3000;  // larger loops are not examined (the search is quadratic)
};

struct CreaseSplit {
    bool found = false;
    // Loop indices of the crease's ends: the border runs from `to` over one face to `from`,
    // and from `from` over the other face back to `to`.
    std::size_t from = 0, to = 0;
    std::vector<Eigen::Vector3f> points;  // the crease between the ends, from `from` towards `to`
};

// `loop`: border positions in order; `normals`: the surface's unit normals at them; l: the
// mean border edge length.
CreaseSplit findCrease(std::span<const Eigen::Vector3f> loop, std::span<const Eigen::Vector3f> normals, float l,
                       const CreaseOptions& options = {});

}  // namespace lithoscan::repair
