// IndexedMesh: a triangle mesh as plain arrays (vertices and index triples), exactly as files
// hold them. It can represent what OpenMesh's half-edge TriMesh cannot (non-manifold edges,
// inconsistent orientation, isolated vertices), so the readers produce it, `stats` measures it,
// and the processing stages convert it to a TriMesh (tri_mesh.h) when they need adjacency.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "geometry/point_cloud.h"

namespace lithoscan {

using Triangle = std::array<std::uint32_t, 3>;

// Face labels (DESIGN.md: per-face scar ids of the synthetic tools and of annotation).
constexpr std::int32_t kLabelNone = 0;     // cortex, the blank's surface, or not labelled
constexpr std::int32_t kLabelFilled = -1;  // a face added by hole filling

struct IndexedMesh {
    PointCloud vertices;                 // positions, optional normals and colours
    std::vector<Triangle> triangles;     // counter-clockwise seen from outside
    std::vector<std::int32_t> faceLabels;  // empty, or one per triangle

    bool hasFaceLabels() const noexcept { return !faceLabels.empty(); }
    IndexedMesh clone() const { return {vertices.clone(), triangles, faceLabels}; }
};

}  // namespace lithoscan
