// Topology and size figures of a triangle mesh, measured on plain arrays so that faults a
// half-edge structure cannot hold (non-manifold edges, flipped faces) are counted too.
// `lithoscan-cli stats` prints these; the quality tests of reconstruction and repair assert them.
#pragma once

#include <cstddef>
#include <optional>

#include "mesh/indexed_mesh.h"

namespace lithoscan {

struct MeshStats {
    std::size_t vertices = 0;
    std::size_t isolatedVertices = 0;      // referenced by no face
    std::size_t faces = 0;
    std::size_t edges = 0;                 // distinct undirected edges
    std::size_t boundaryEdges = 0;         // in exactly one face
    std::size_t boundaryLoops = 0;         // closed chains of boundary edges (open chains count too)
    std::size_t nonManifoldEdges = 0;      // in three or more faces
    std::size_t inconsistentEdges = 0;     // in two faces that run it the same way
    std::size_t degenerateFaces = 0;       // repeated vertex, or no area
    std::size_t components = 0;            // face sets connected through shared vertices
    double area = 0.0;                     // mm^2
    std::optional<double> volume;          // mm^3, only for a closed, manifold, consistent mesh

    bool closed() const noexcept { return boundaryEdges == 0 && nonManifoldEdges == 0 && faces > 0; }
    bool manifoldAndConsistent() const noexcept { return nonManifoldEdges == 0 && inconsistentEdges == 0; }
};

MeshStats computeMeshStats(const IndexedMesh& mesh);

}  // namespace lithoscan
