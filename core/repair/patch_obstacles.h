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

namespace lithoscan::repair {

class PatchObstacles {
public:
    // `faces` over `points` (all three must outlive this); `up`: per point, a normal turned
    // like the surface's side of the faces (or zero), which tells a triangle's side;
    // `cell`: the grid's cell size, about twice the border's mean edge length.
    PatchObstacles(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> up,
                   std::span<const Triangle> faces, float cell);

    // Whether triangle t (over the same points) cuts one of the faces, other than in the
    // vertices or the edge it shares with it (a face on a shared edge folded onto the
    // obstacle counts as cutting it), or lies over one along the surface (patch_obstacles.cpp).
    // `sectorsChecked`: the caller has compared the sectors about t's vertices already, so
    // faces that share a vertex with t are not tested.
    bool cuts(const Triangle& t, bool sectorsChecked = false) const;

private:
    std::uint64_t key(int x, int y, int z) const;

    std::span<const Eigen::Vector3f> points_, up_;
    std::span<const Triangle> faces_;
    float inv_ = 1.f;
    Eigen::Vector3f lo_, hi_;  // the faces' box
    std::vector<Eigen::Vector3f> boxLo_, boxHi_;  // each face's
    // A face's plane: whether a triangle's shadow in it lies clear of the face (a separating
    // line among the six edges' normals, with a margin: a shadow that nearly touches is
    // tested exactly).
    struct Frame {
        Eigen::Vector3f origin, u, v;
        Eigen::Vector2f corner[3];
        Eigen::Vector2f flat(const Eigen::Vector3f& p) const { return {(p - origin).dot(u), (p - origin).dot(v)}; }
        bool apart(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) const;
    };
    std::vector<Frame> frame_;

    std::size_t slot(std::uint64_t key) const;
    static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
    // Cell c holds face_[start_[c] .. start_[c+1]); slotKey_ / slotCell_: the cells' keys in
    // an open-addressing table.
    std::vector<std::uint32_t> start_, face_;
    std::vector<std::uint64_t> slotKey_;
    std::vector<std::uint32_t> slotCell_;
};

}  // namespace lithoscan::repair
