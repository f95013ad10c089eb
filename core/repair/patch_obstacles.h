// The faces a hole's patch must not cut through (issue 4: "free of self-intersections"; beyond
// the seed paper's section V, which triangulates the new points without looking at the
// surface around them). The rings of step (6) are computed from the points alone, and the
// triangle assembly only compares sectors about a shared vertex: where an existing face
// reaches into the hole (a thin spike of the border, Fig. 12's scraper), two new points on
// either side of it are each other's ring neighbours, and their triangle lies over the spike
// without sharing a vertex with it. The minimum-area closing of what is left then folds a face
// over the spike as well. These obstacles let the assembly refuse such triangles (and let the
// closing choose another triangulation): the fixed faces about the hole in a hash grid, each
// candidate tested against those near it with the same pair test that counts the
// self-intersections (self_intersection.h).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"

namespace lithoscan {

class PatchObstacles {
public:
    // `faces` over `points` (both must outlive this); `cell`: the grid's cell size, about
    // twice the border's mean edge length.
    PatchObstacles(std::span<const Eigen::Vector3f> points, std::span<const Triangle> faces, float cell);

    // Whether triangle t (over the same points) cuts one of the faces, other than in the
    // vertices or the edge it shares with it (a face on a shared edge folded onto the
    // obstacle counts as cutting it).
    bool cuts(const Triangle& t) const;

private:
    std::uint64_t key(int x, int y, int z) const;

    std::span<const Eigen::Vector3f> points_;
    std::span<const Triangle> faces_;
    float inv_ = 1.f;
    Eigen::Vector3f lo_, hi_;  // the faces' box
    // Cells (hashed key, sorted) and the faces in each: keys_[i] holds face_[start_[i] .. start_[i+1]).
    std::vector<std::uint64_t> keys_;
    std::vector<std::uint32_t> start_, face_;
};

}  // namespace lithoscan
