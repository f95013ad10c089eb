// What catalogue_worker's saves hold (issue 14, "Safety"), shared by the worker and
// test_catalogue_processes.cpp so that the test knows the right answer of save N: a grid mesh
// lifted to height N, per-face mesh labels and annotation labels that both depend on N. A
// catalogue whose newest mesh, annotation version and notes do not all say the same N holds
// parts of different saves.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/tri_mesh.h"

namespace lithoscan::test::worker {

// A GRID x GRID square of quads split into two triangles each: 2 * GRID^2 faces.
constexpr int kDefaultGrid = 160;  // 51 200 faces, 25 921 vertices
constexpr double kLiftPerSave = 0.5;  // mm: save N's mesh lies at z = N * kLiftPerSave
constexpr const char* kAnnotationSet = "scars";

inline std::size_t faceCount(int grid) { return 2u * static_cast<std::size_t>(grid) * static_cast<std::size_t>(grid); }

// The label of face f in the mesh of save N, and in the annotation set of save N.
inline std::int32_t meshLabel(std::size_t face, int save) { return static_cast<std::int32_t>((face / 97 + static_cast<std::size_t>(save)) % 9); }
inline std::int32_t annotationLabel(std::size_t face, int save) {
    return static_cast<std::int32_t>((face / 61 + 2u * static_cast<std::size_t>(save)) % 13);
}

inline std::string notesOf(int save) { return "save " + std::to_string(save); }

// The flat grid, faces in a fixed order (face f of the OM file is face f here).
inline TriMesh gridMesh(int grid) {
    TriMesh mesh;
    const int n = grid + 1;
    std::vector<TriMesh::VertexHandle> v(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
            v[static_cast<std::size_t>(y * n + x)] = mesh.add_vertex(TriMesh::Point(static_cast<float>(x), static_cast<float>(y), 0.0f));
    for (int y = 0; y < grid; ++y) {
        for (int x = 0; x < grid; ++x) {
            const auto at = [&](int i, int j) { return v[static_cast<std::size_t>(j * n + i)]; };
            mesh.add_face(at(x, y), at(x + 1, y), at(x + 1, y + 1));
            mesh.add_face(at(x, y), at(x + 1, y + 1), at(x, y + 1));
        }
    }
    return mesh;
}

// Makes `mesh` (a gridMesh) the mesh of save N: its height and its face labels.
inline void makeSave(TriMesh& mesh, int save) {
    const float z = static_cast<float>(save * kLiftPerSave);
    for (auto vh : mesh.vertices()) {
        TriMesh::Point p = mesh.point(vh);
        p[2] = z;
        mesh.set_point(vh, p);
    }
    for (auto fh : mesh.faces()) mesh.setFaceLabel(fh, meshLabel(static_cast<std::size_t>(fh.idx()), save));
}

inline std::vector<std::int32_t> annotationLabels(std::size_t faces, int save) {
    std::vector<std::int32_t> labels(faces);
    for (std::size_t f = 0; f < faces; ++f) labels[f] = annotationLabel(f, save);
    return labels;
}

}  // namespace lithoscan::test::worker
