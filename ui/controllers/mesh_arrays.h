// A mesh as the viewport and the annotation document take it: float xyz per vertex, vertex
// triples, a label per face (core's IndexedMesh flattened). Loading one from a catalogue runs
// in a worker thread with its own connection (Qt SQL connections belong to one thread).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/indexed_mesh.h"

namespace lithoscan::ui {

struct MeshArrays {
    std::vector<float> xyz;
    std::vector<std::uint32_t> triangles;
    std::vector<std::int32_t> labels;
    std::size_t vertexCount() const { return xyz.size() / 3; }
    std::size_t faceCount() const { return triangles.size() / 3; }
};

MeshArrays toArrays(const IndexedMesh& mesh);
// The artifact's current mesh from the catalogue at `location`, with the newest version of
// annotation set `set` as its labels when there is one (else the mesh's own labels).
MeshArrays loadArtifactMesh(const std::string& location, std::int64_t artifactId, const std::string& set = "scars");

}  // namespace lithoscan::ui
