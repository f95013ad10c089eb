// Readers and writers of point clouds and meshes, chosen by the file's extension.
// Formats: PLY (ascii, binary little and big endian), XYZ/TXT/CSV, OFF, OBJ, STL (ascii and
// binary), PCD (ascii and binary, as PCL writes them), and OpenMesh's OM for TriMesh.
// Every failure is an IoError that names the file and the line or byte offset and what was
// expected; writes go to a temporary file beside the target that replaces it only when complete.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/point_cloud.h"
#include "mesh/indexed_mesh.h"
#include "mesh/tri_mesh.h"

namespace lithoscan {

enum class FileFormat { Ply, Xyz, Off, Obj, Stl, Pcd, Om };

// The format of a path by its extension (case-insensitive); throws IoError for an unknown one.
FileFormat formatFromPath(const std::filesystem::path& path);
// The same without throwing: empty for an unknown extension.
std::optional<FileFormat> formatFromExtension(std::string_view extension) noexcept;  // ".ply" or "ply"
const char* formatName(FileFormat f) noexcept;
// The extensions of a format, lower case with the dot (".xyz", ".txt", ".csv"), for file dialogs.
std::span<const std::string_view> formatExtensions(FileFormat f) noexcept;
// True for formats that can hold faces (PLY, OFF, OBJ, STL, OM).
bool formatHoldsFaces(FileFormat f) noexcept;

enum class Encoding { Binary, Ascii };
enum class Endian { Little, Big };

struct WriteOptions {
    Encoding encoding = Encoding::Binary;  // formats with both (PLY, STL, PCD); others are text
    Endian endian = Endian::Little;        // binary PLY only
    int precision = 9;                     // significant digits of floats in text formats
    bool writeNormals = true;              // when the data has them
    bool writeColors = true;               // when the data has them (PLY, OFF, OBJ, PCD)
    bool writeLabels = true;               // per-face `int label` (PLY, OM)
    bool writeIntensity = true;            // when the data has it (PLY `float intensity`, PCD)
    bool writeHeads = true;                // when the data has them (PLY `uchar head`: 0-3 = A-D, 255 unknown)
    // fsync the file before it replaces the target (and the folder after), so that a crash or
    // power loss leaves the old file or the complete new one. Off only for scratch files.
    bool syncToDisk = true;
    // Lines of free text about the file, each without line breaks: PLY writes them as `comment`
    // lines after its own; binary STL puts the first one (cut to 80 bytes) in its header
    // instead of the default text. Other formats ignore them.
    std::vector<std::string> comments;
};

// Points from any supported file; a mesh file yields its vertices (with their normals).
// What each format carries: PLY everything (normals, colours, intensity, heads, face labels);
// XYZ/TXT/CSV positions and normals; OFF normals and colours; OBJ normals; STL positions only;
// PCD normals, colours and intensity (NaN points of organised clouds are dropped).
PointCloud readPointCloud(const std::filesystem::path& path);
// A mesh from any face-holding format; a point-only format yields vertices and no triangles.
IndexedMesh readMesh(const std::filesystem::path& path);

// STL holds triangles only, so a cloud (or a mesh without faces) is refused for it with IoError
// rather than written as an empty file. Inconsistent data (a channel of the wrong length, an
// index past the vertices, a label count that differs from the triangle count, a precision
// outside 1-17) is InvalidArgument, before any file is touched.
void writePointCloud(const std::filesystem::path& path, const PointCloud& cloud, const WriteOptions& options = {});
// Point-only formats write the vertices; STL drops labels and shared vertices by its nature;
// OFF and OBJ drop labels; OM goes through toTriMesh (non-manifold faces on copied vertices).
void writeMesh(const std::filesystem::path& path, const IndexedMesh& mesh, const WriteOptions& options = {});

// TriMesh through OpenMesh's OM format (keeps every persistent property, labels among them)
// or, for the other formats, through IndexedMesh.
TriMesh readTriMesh(const std::filesystem::path& path);
void writeTriMesh(const std::filesystem::path& path, const TriMesh& mesh, const WriteOptions& options = {});

}  // namespace lithoscan
