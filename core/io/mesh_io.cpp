// The public entry points of mesh_io.h: the format by extension, then its reader or writer.
#include "io/mesh_io.h"

#include <string>

#include "base/error.h"
#include "io/formats.h"

namespace lithoscan {
namespace io {

void validateForWrite(const MeshView& mesh, const WriteOptions& options) {
    const PointCloud& v = mesh.vertices;
    const std::size_t n = v.size();
    auto channel = [n](const char* name, bool on, std::size_t size) {
        if (on && size != n) {
            throw InvalidArgument(std::string("cannot write: the cloud has ") + std::to_string(n) + " points but " +
                                  std::to_string(size) + " " + name);
        }
    };
    channel("y values", true, v.ys().size());
    channel("z values", true, v.zs().size());
    channel("normals", v.hasNormals(), std::min({v.nxs().size(), v.nys().size(), v.nzs().size()}));
    channel("colours", v.hasColors(), v.colors().size());
    channel("intensities", v.hasIntensity(), v.intensity().size());
    channel("head ids", v.hasHeads(), v.heads().size());
    if (!mesh.faceLabels.empty() && mesh.faceLabels.size() != mesh.triangles.size()) {
        throw InvalidArgument("cannot write: " + std::to_string(mesh.faceLabels.size()) + " face labels for " +
                              std::to_string(mesh.triangles.size()) + " triangles");
    }
    if (!mesh.faceColors.empty() && mesh.faceColors.size() != mesh.triangles.size()) {
        throw InvalidArgument("cannot write: " + std::to_string(mesh.faceColors.size()) + " face colours for " +
                              std::to_string(mesh.triangles.size()) + " triangles");
    }
    for (std::size_t k = 0; k < options.comments.size(); ++k) {
        if (options.comments[k].find_first_of("\r\n") != std::string::npos) {
            throw InvalidArgument("cannot write: comment " + std::to_string(k) + " contains a line break");
        }
    }
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        for (std::uint32_t i : mesh.triangles[f]) {
            if (i >= n) {
                throw InvalidArgument("cannot write: triangle " + std::to_string(f) + " refers to vertex " +
                                      std::to_string(i) + " of " + std::to_string(n));
            }
        }
    }
    if (options.precision < 1 || options.precision > 17) {
        throw InvalidArgument("text precision must be 1 to 17 significant digits, got " +
                              std::to_string(options.precision));
    }
}

}  // namespace io

namespace {

IndexedMesh readAny(const std::filesystem::path& path, FileFormat format) {
    switch (format) {
        case FileFormat::Ply: return io::readPly(path);
        case FileFormat::Xyz: return io::readXyz(path);
        case FileFormat::Off: return io::readOff(path);
        case FileFormat::Obj: return io::readObj(path);
        case FileFormat::Stl: return io::readStl(path);
        case FileFormat::Pcd: return io::readPcd(path);
        case FileFormat::Om: return toIndexedMesh(io::readOm(path));
    }
    throw IoError(path, "unsupported format");
}

void writeAny(const std::filesystem::path& path, FileFormat format, const io::MeshView& view,
              const WriteOptions& options) {
    switch (format) {
        case FileFormat::Ply: return io::writePly(path, view, options);
        case FileFormat::Xyz: return io::writeXyz(path, view, options);
        case FileFormat::Off: return io::writeOff(path, view, options);
        case FileFormat::Obj: return io::writeObj(path, view, options);
        case FileFormat::Stl:
            if (view.triangles.empty() && !view.vertices.empty()) {
                // STL has no vertices of its own: the points would silently vanish.
                throw IoError(path, "STL holds triangles only; " + std::to_string(view.vertices.size()) +
                                        " points without faces cannot be written to it (use PLY, XYZ or PCD)");
            }
            return io::writeStl(path, view, options);
        case FileFormat::Pcd: return io::writePcd(path, view, options);
        case FileFormat::Om: break;  // handled by the callers through TriMesh
    }
    throw IoError(path, "unsupported format");
}

}  // namespace

PointCloud readPointCloud(const std::filesystem::path& path) { return readAny(path, formatFromPath(path)).vertices; }

IndexedMesh readMesh(const std::filesystem::path& path) { return readAny(path, formatFromPath(path)); }

void writePointCloud(const std::filesystem::path& path, const PointCloud& cloud, const WriteOptions& options) {
    const FileFormat format = formatFromPath(path);
    const io::MeshView view{cloud, {}, {}};
    if (format == FileFormat::Om) {
        io::validateForWrite(view, options);
        IndexedMesh points;
        points.vertices = cloud.clone();
        return io::writeOm(path, toTriMesh(points), options);
    }
    writeAny(path, format, view, options);
}

void writeMesh(const std::filesystem::path& path, const IndexedMesh& mesh, const WriteOptions& options) {
    const FileFormat format = formatFromPath(path);
    const io::MeshView view{mesh.vertices, mesh.triangles, mesh.faceLabels};
    if (format == FileFormat::Om) {
        io::validateForWrite(view, options);
        return io::writeOm(path, toTriMesh(mesh), options);
    }
    writeAny(path, format, view, options);
}

TriMesh readTriMesh(const std::filesystem::path& path) {
    const FileFormat format = formatFromPath(path);
    if (format == FileFormat::Om) return io::readOm(path);
    return toTriMesh(readAny(path, format));
}

void writeTriMesh(const std::filesystem::path& path, const TriMesh& mesh, const WriteOptions& options) {
    const FileFormat format = formatFromPath(path);
    if (format == FileFormat::Om) return io::writeOm(path, mesh, options);
    const IndexedMesh plain = toIndexedMesh(mesh);
    writeAny(path, format, {plain.vertices, plain.triangles, plain.faceLabels}, options);
}

}  // namespace lithoscan
