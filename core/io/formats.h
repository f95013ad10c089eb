// The per-format readers and writers behind mesh_io.h (internal to core/io, and to the
// catalogue's exporters, which need per-face colours). Readers return an IndexedMesh (a point
// format gives vertices only); writers take a MeshView so that writing a point cloud does not
// copy it into a mesh first.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>

#include "io/mesh_io.h"

namespace lithoscan::io {

struct MeshView {
    const PointCloud& vertices;
    std::span<const Triangle> triangles;        // empty for a point cloud
    std::span<const std::int32_t> faceLabels;   // empty, or one per triangle
    std::span<const Rgb> faceColors = {};       // empty, or one per triangle (PLY face red green blue)
};

// Checks what the writers rely on: channel sizes, triangle indices, label count, precision.
// InvalidArgument otherwise, before any file is touched.
void validateForWrite(const MeshView& mesh, const WriteOptions& options);

IndexedMesh readPly(const std::filesystem::path& path);
void writePly(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options);

IndexedMesh readXyz(const std::filesystem::path& path);
void writeXyz(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options);

IndexedMesh readOff(const std::filesystem::path& path);
void writeOff(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options);

IndexedMesh readObj(const std::filesystem::path& path);
void writeObj(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options);

IndexedMesh readStl(const std::filesystem::path& path);
void writeStl(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options);

IndexedMesh readPcd(const std::filesystem::path& path);
void writePcd(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options);

TriMesh readOm(const std::filesystem::path& path);
void writeOm(const std::filesystem::path& path, const TriMesh& mesh, const WriteOptions& options);

}  // namespace lithoscan::io
