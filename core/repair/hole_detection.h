// Hole detection, step (1) of the seed paper's hole filling (section V): holes are found from
// boundary edges. Every boundary loop of a closed artifact's mesh is a hole; each loop carries
// the figures a size limit asks about (edges, diameter) and the mean border edge length l of
// the paper's equation (4).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"

namespace lithoscan::repair {

// Faces around each vertex, in CSR form. Dense (vertexFaces): the faces of vertex v are
// face[start[v] .. start[v+1]). Sparse (borderVertexFaces): only the vertices in `vertex`
// (ascending) list faces, those of vertex[i] being face[start[i] .. start[i+1]); the table's
// size is that of the border, not of the mesh.
struct VertexFaces {
    std::vector<std::uint32_t> start, face;
    std::vector<std::uint32_t> vertex;  // sparse only
    bool sparse = false;

    std::span<const std::uint32_t> of(std::uint32_t v) const noexcept {
        std::size_t i = v;
        if (sparse) {
            const auto it = std::lower_bound(vertex.begin(), vertex.end(), v);
            if (it == vertex.end() || *it != v) return {};
            i = static_cast<std::size_t>(it - vertex.begin());
        }
        return {face.data() + start[i], face.data() + start[i + 1]};
    }
};
VertexFaces vertexFaces(const IndexedMesh& mesh);

// The same, but only for the vertices on a border (the ring of faces about every hole, all
// that hole filling reads); other vertices list no faces. Much cheaper than the whole table on
// a large mesh with small holes: the border vertices are found in one pass over the faces,
// each vertex summing a 16-bit hash of the vertex after it in each of its faces and
// subtracting that of the vertex before it. About a closed fan every neighbour comes once
// after and once before, so the sum is zero; about a border with one gap the sum is the
// difference of the hashes of the gap's two border neighbours, zero only by a collision
// (probability 2^-16). A border vertex missed so is caught from its border neighbours (their
// edge to it has one face), and the pass is then done again with 32-bit sums of a bijective
// hash, exact at one gap (2^-32 with two or more). Vertices with a nonzero sum (on a border,
// or where the surface is not manifold) get their faces, and findHoles checks their edges
// exactly.
VertexFaces borderVertexFaces(const IndexedMesh& mesh);

struct Hole {
    // The border vertices in order. Every step loop[i] -> loop[i+1] (and back to loop[0]) is a
    // half-edge that no face runs while one face runs its reverse: a face filling the hole
    // runs it this way, so the filled surface is oriented like its surroundings.
    std::vector<std::uint32_t> loop;
    double perimeter = 0;       // mm
    double meanEdgeLength = 0;  // mm, the paper's l (equation 4)
    double diameter = 0;        // mm, the largest distance between two border vertices

    std::size_t edges() const noexcept { return loop.size(); }
};

// The boundary loops of a mesh whose faces are consistently oriented, in a deterministic order
// (by their smallest half-edge). Where two loops touch at a vertex, or a loop touches itself,
// the walk turns about the vertex through its faces, so each loop is one gap's border; a walk
// that cannot be closed (faces that disagree on their orientation) is left out. `around` may
// be the whole table or borderVertexFaces.
std::vector<Hole> findHoles(const IndexedMesh& mesh);
std::vector<Hole> findHoles(const IndexedMesh& mesh, const VertexFaces& around);

// Edge lengths and diameter of a loop of positions (exact diameter up to 4096 vertices, the
// larger of two farthest-point sweeps above that).
void measureLoop(std::span<const Eigen::Vector3f> loop, Hole& figures);

}  // namespace lithoscan::repair
