// PLY writing (format: see ply_header.h): binary little endian by default, big endian or ascii
// on request. Vertices carry x y z as float and, when present and wanted, nx ny nz (float),
// red green blue (uchar), intensity (float) and head (uchar, 0-3 for A-D, 255 unknown); faces
// are "list uchar int vertex_indices" with an optional "int label" and optional per-face
// "uchar red green blue" (the colour of the face's label, as MeshLab and CloudCompare show
// face colours). WriteOptions::comments become "comment" lines after Lithoscan's own.
//
// Binary records are assembled straight into the output buffer, a block of records at a time,
// so writing costs one pass over the arrays and one large write() per few megabytes.
#include <algorithm>
#include <string>

#include "io/atomic_file.h"
#include "io/byte_order.h"
#include "io/formats.h"
#include "io/text_output.h"

namespace lithoscan::io {
namespace {

struct Channels {
    bool normals = false, colors = false, intensity = false, heads = false, faces = false, labels = false;
    bool faceColors = false;
};

Channels channelsToWrite(const MeshView& mesh, const WriteOptions& o) {
    const PointCloud& v = mesh.vertices;
    Channels c;
    c.normals = o.writeNormals && v.hasNormals();
    c.colors = o.writeColors && v.hasColors();
    c.intensity = o.writeIntensity && v.hasIntensity();
    c.heads = o.writeHeads && v.hasHeads();
    c.faces = !mesh.triangles.empty();
    c.labels = c.faces && o.writeLabels && !mesh.faceLabels.empty();
    c.faceColors = c.faces && o.writeColors && !mesh.faceColors.empty();
    return c;
}

std::string header(const MeshView& mesh, const Channels& c, const WriteOptions& o) {
    std::string h = "ply\nformat ";
    h += o.encoding == Encoding::Ascii ? "ascii" : o.endian == Endian::Little ? "binary_little_endian" : "binary_big_endian";
    h += " 1.0\ncomment written by Lithoscan\n";
    for (const std::string& comment : o.comments) h += "comment " + comment + "\n";
    h += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
    h += "property float x\nproperty float y\nproperty float z\n";
    if (c.normals) h += "property float nx\nproperty float ny\nproperty float nz\n";
    if (c.colors) h += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if (c.intensity) h += "property float intensity\n";
    if (c.heads) h += "property uchar head\n";
    if (c.faces) {
        h += "element face " + std::to_string(mesh.triangles.size()) + "\n";
        // Indices are written as 32-bit words; beyond 2^31 vertices only "uint" names them right.
        h += mesh.vertices.size() > 0x7fffffffu ? "property list uchar uint vertex_indices\n"
                                                : "property list uchar int vertex_indices\n";
        if (c.labels) h += "property int label\n";
        if (c.faceColors) h += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    }
    return h + "end_header\n";
}

void writeBinaryBody(AtomicFileWriter& out, const MeshView& mesh, const Channels& c, bool swap) {
    const PointCloud& v = mesh.vertices;
    const std::size_t vertexSize = 12 + (c.normals ? 12 : 0) + (c.colors ? 3 : 0) + (c.intensity ? 4 : 0) + (c.heads ? 1 : 0);
    const std::size_t perBlock = AtomicFileWriter::kBufferSize / 2 / vertexSize;
    const float *x = v.xs().data(), *y = v.ys().data(), *z = v.zs().data();
    for (std::size_t first = 0; first < v.size(); first += perBlock) {
        const std::size_t n = std::min(perBlock, v.size() - first);
        char* p = out.reserve(n * vertexSize);
        for (std::size_t i = first; i < first + n; ++i) {
            storeScalar(p, x[i], swap);
            storeScalar(p + 4, y[i], swap);
            storeScalar(p + 8, z[i], swap);
            p += 12;
            if (c.normals) {
                storeScalar(p, v.nxs()[i], swap);
                storeScalar(p + 4, v.nys()[i], swap);
                storeScalar(p + 8, v.nzs()[i], swap);
                p += 12;
            }
            if (c.colors) {
                const Rgb& rgb = v.colors()[i];
                p[0] = static_cast<char>(rgb[0]);
                p[1] = static_cast<char>(rgb[1]);
                p[2] = static_cast<char>(rgb[2]);
                p += 3;
            }
            if (c.intensity) {
                storeScalar(p, v.intensity()[i], swap);
                p += 4;
            }
            if (c.heads) *p++ = static_cast<char>(static_cast<std::uint8_t>(v.heads()[i]));
        }
        out.advance(n * vertexSize);
    }
    if (!c.faces) return;
    const std::size_t faceSize = 13 + (c.labels ? 4 : 0) + (c.faceColors ? 3 : 0);
    const std::size_t facesPerBlock = AtomicFileWriter::kBufferSize / 2 / faceSize;
    const std::size_t faces = mesh.triangles.size();
    for (std::size_t first = 0; first < faces; first += facesPerBlock) {
        const std::size_t n = std::min(facesPerBlock, faces - first);
        char* p = out.reserve(n * faceSize);
        for (std::size_t f = first; f < first + n; ++f) {
            const Triangle& t = mesh.triangles[f];
            *p = 3;
            storeScalar(p + 1, t[0], swap);
            storeScalar(p + 5, t[1], swap);
            storeScalar(p + 9, t[2], swap);
            p += 13;
            if (c.labels) {
                storeScalar(p, mesh.faceLabels[f], swap);
                p += 4;
            }
            if (c.faceColors) {
                const Rgb& rgb = mesh.faceColors[f];
                p[0] = static_cast<char>(rgb[0]);
                p[1] = static_cast<char>(rgb[1]);
                p[2] = static_cast<char>(rgb[2]);
                p += 3;
            }
        }
        out.advance(n * faceSize);
    }
}

void writeAsciiBody(AtomicFileWriter& file, const MeshView& mesh, const Channels& c, int precision) {
    const PointCloud& v = mesh.vertices;
    TextOut out(file, precision);
    for (std::size_t i = 0; i < v.size(); ++i) {
        out.number(v.xs()[i]).put(' ').number(v.ys()[i]).put(' ').number(v.zs()[i]);
        if (c.normals) out.put(' ').number(v.nxs()[i]).put(' ').number(v.nys()[i]).put(' ').number(v.nzs()[i]);
        if (c.colors) {
            const Rgb& rgb = v.colors()[i];
            out.put(' ').integer(rgb[0]).put(' ').integer(rgb[1]).put(' ').integer(rgb[2]);
        }
        if (c.intensity) out.put(' ').number(v.intensity()[i]);
        if (c.heads) out.put(' ').integer(static_cast<std::uint8_t>(v.heads()[i]));
        out.put('\n');
    }
    if (!c.faces) return;
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        const Triangle& t = mesh.triangles[f];
        out.put("3 ").integer(t[0]).put(' ').integer(t[1]).put(' ').integer(t[2]);
        if (c.labels) out.put(' ').integer(mesh.faceLabels[f]);
        if (c.faceColors) {
            const Rgb& rgb = mesh.faceColors[f];
            out.put(' ').integer(rgb[0]).put(' ').integer(rgb[1]).put(' ').integer(rgb[2]);
        }
        out.put('\n');
    }
}

}  // namespace

void writePly(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options) {
    validateForWrite(mesh, options);
    const Channels c = channelsToWrite(mesh, options);
    AtomicFileWriter out(path, options.syncToDisk);
    out.write(header(mesh, c, options));
    if (options.encoding == Encoding::Ascii) writeAsciiBody(out, mesh, c, options.precision);
    else writeBinaryBody(out, mesh, c, needsSwap(options.endian == Endian::Little));
    out.commit();
}

}  // namespace lithoscan::io
