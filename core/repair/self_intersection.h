// Self-intersections of a triangle mesh: pairs of faces that cut through each other, or that
// overlap when they lie in one plane (a patch folded onto itself). Used to check that hole
// filling adds none; a hash grid finds the face pairs whose boxes meet, and the triangle pair
// test works with orientation determinants in double precision (segment against triangle,
// Moller 1997 in spirit), with a separate test for pairs in one plane.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"

namespace lithoscan::repair {

struct SelfIntersections {
    std::size_t pairs = 0;  // intersecting pairs of faces
    std::vector<std::pair<std::uint32_t, std::uint32_t>> examples;  // the first few, for messages
};

// Pairs of faces that intersect other than in what they share (a common edge or vertex), of
// which at least one is in `faces` (every face when `faces` is empty).
// The pair test that findSelfIntersections counts with: do faces a and b (vertex ids and
// positions) intersect other than in the vertices or the edge they share?
bool facesIntersect(const std::array<std::uint32_t, 3>& a, const std::array<Eigen::Vector3d, 3>& pa,
                    const std::array<std::uint32_t, 3>& b, const std::array<Eigen::Vector3d, 3>& pb);

SelfIntersections findSelfIntersections(const IndexedMesh& mesh, std::span<const std::uint32_t> faces = {});

}  // namespace lithoscan::repair
