// STL (3D Systems, "StereoLithography Interface Specification", 1989): binary, an 80-byte
// header, a little-endian uint32 triangle count and 50 bytes per triangle (normal, three
// vertices, a 16-bit attribute); or ascii, "solid name", facets of "facet normal ... outer loop
// vertex x y z (three times) endloop endfacet", "endsolid". Which one a file is follows from its
// size: a binary file is exactly 84 + 50 n bytes for the n in its header, even when the header
// begins with "solid" as many exporters write it. Corners are merged into shared vertices when
// bit-identical, so the result is an indexed mesh. Stored facet normals are not kept (they are
// per face, and recomputed from the vertices on writing). A binary file's 80-byte header holds
// the first of WriteOptions::comments when there is one (and it does not begin with "solid").
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>

#include "io/atomic_file.h"
#include "io/byte_order.h"
#include "io/file_bytes.h"
#include "io/formats.h"
#include "io/memory_hint.h"
#include "io/text_output.h"
#include "io/text_scanner.h"
#include "io/vertex_welder.h"

namespace lithoscan::io {
namespace {

constexpr std::size_t kHeaderSize = 84;
constexpr std::size_t kTriangleSize = 50;
constexpr std::uint64_t kMaxTriangles = 0xffffffffull / 3;  // corners must stay indexable

// Text bytes only: ascii STL never holds control characters other than whitespace.
bool looksLikeText(std::string_view bytes) noexcept {
    const std::size_t n = std::min<std::size_t>(bytes.size(), 4096);
    for (std::size_t i = 0; i < n; ++i) {
        const auto c = static_cast<unsigned char>(bytes[i]);
        if (c < 0x09 || (c > 0x0d && c < 0x20)) return false;
    }
    return true;
}

bool startsWithSolid(std::string_view bytes) noexcept {
    std::size_t i = 0;
    while (i < bytes.size() && isBlank(bytes[i])) ++i;
    return bytes.substr(i, 5) == "solid" && (bytes.size() == i + 5 || isBlank(bytes[i + 5]) || bytes[i + 5] == '\n');
}

IndexedMesh readBinary(const std::filesystem::path& path, std::string_view bytes, std::uint64_t n) {
    if (n > kMaxTriangles) {
        throw IoError(path, FileLocation::atByte(80), "binary STL with " + std::to_string(n) + " triangles: more than can be indexed");
    }
    const bool swap = needsSwap(true);
    VertexWelder welder(n * 3);
    IndexedMesh mesh;
    mesh.triangles.reserve(n);
    prefaultCapacity(mesh.triangles);
    mesh.triangles.resize(n);
    const char* p = bytes.data() + kHeaderSize;
    for (std::uint64_t f = 0; f < n; ++f, p += kTriangleSize) {
        Triangle& t = mesh.triangles[f];
        for (int k = 0; k < 3; ++k) {
            const char* v = p + 12 + 12 * k;
            const float x = loadScalar<float>(v, swap), y = loadScalar<float>(v + 4, swap), z = loadScalar<float>(v + 8, swap);
            if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
                throw IoError(path, FileLocation::atByte(static_cast<std::uint64_t>(v - bytes.data())),
                              "triangle " + std::to_string(f) + " has a vertex that is not a finite number");
            }
            t[k] = welder.add(x, y, z);
        }
    }
    mesh.vertices = welder.takeVertices();
    return mesh;
}

// Whitespace-separated tokens across lines, each with its line number: ascii STL puts no
// meaning in line breaks, and some exporters write a facet on one line. Messages name the
// facet being read (-1: none); they are composed only on failure.
class TokenStream {
public:
    TokenStream(std::string_view text, const std::filesystem::path& path) : scan_(text, path) {}

    bool next(std::string_view& token) {
        if (!pending_.empty()) {
            token = pending_;
            pending_ = {};
            return true;
        }
        while (!tokens_.next(token)) {
            std::string_view line;
            if (!scan_.nextLine(line)) return false;
            tokens_ = Tokenizer(line);
        }
        return true;
    }
    void expect(std::string_view word, std::int64_t facet) {
        std::string_view token;
        if (!next(token)) fail("the file ends" + where(facet) + "; expected '" + std::string(word) + "'");
        if (token != word) fail("expected '" + std::string(word) + "'" + where(facet) + ", found " + quoteToken(token));
    }
    float number(std::int64_t facet) {
        std::string_view token;
        if (!next(token)) fail("the file ends" + where(facet) + "; expected a number");
        float v;
        if (!parseFloat(token, v) || !std::isfinite(v)) fail("expected a finite number" + where(facet) + ", found " + quoteToken(token));
        return v;
    }
    // A solid's name: the rest of its line, up to a keyword when a whole solid is on one line.
    void skipName(std::string_view stopAt) {
        for (std::string_view token; tokens_.next(token);) {
            if (token == stopAt) {
                pending_ = token;
                return;
            }
        }
    }
    [[noreturn]] void fail(const std::string& message) const { scan_.fail(message); }

private:
    static std::string where(std::int64_t facet) { return facet < 0 ? std::string() : " in facet " + std::to_string(facet); }

    TextScanner scan_;
    Tokenizer tokens_{{}};
    std::string_view pending_;  // a token read ahead by skipName
};

IndexedMesh readAscii(const std::filesystem::path& path, std::string_view text) {
    TokenStream in(text, path);
    VertexWelder welder(text.size() / 80);  // about 250 bytes of text per facet
    IndexedMesh mesh;
    std::string_view token;
    in.expect("solid", -1);
    in.skipName("facet");
    bool inSolid = true;
    while (in.next(token)) {
        if (!inSolid) {
            if (token != "solid") in.fail("expected 'solid' or the end of the file, found " + quoteToken(token));
            in.skipName("facet");
            inSolid = true;
            continue;
        }
        if (token == "endsolid") {
            in.skipName("solid");
            inSolid = false;
            continue;
        }
        if (token != "facet") in.fail("expected 'facet' or 'endsolid', found " + quoteToken(token));
        const auto facet = static_cast<std::int64_t>(mesh.triangles.size());
        in.expect("normal", facet);
        for (int k = 0; k < 3; ++k) (void)in.number(facet);
        in.expect("outer", facet);
        in.expect("loop", facet);
        Triangle t{};
        for (int k = 0; k < 3; ++k) {
            in.expect("vertex", facet);
            const float x = in.number(facet), y = in.number(facet), z = in.number(facet);
            t[k] = welder.add(x, y, z);
        }
        in.expect("endloop", facet);  // a fourth vertex fails here: STL facets are triangles
        in.expect("endfacet", facet);
        mesh.triangles.push_back(t);
        if (mesh.triangles.size() > kMaxTriangles) in.fail("more triangles than can be indexed");
    }
    if (inSolid) in.fail("the file ends without 'endsolid'");
    mesh.vertices = welder.takeVertices();
    return mesh;
}

Eigen::Vector3f facetNormal(const PointCloud& v, const Triangle& t) {
    const Eigen::Vector3f n = (v.position(t[1]) - v.position(t[0])).cross(v.position(t[2]) - v.position(t[0]));
    const float len = n.norm();
    return len > 0.f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::Zero();
}

}  // namespace

IndexedMesh readStl(const std::filesystem::path& path) {
    const FileBytes file = readWholeFile(path);
    const std::string_view bytes = file.view();
    if (bytes.size() >= kHeaderSize) {
        const std::uint64_t n = loadScalar<std::uint32_t>(bytes.data() + 80, needsSwap(true));
        if (kHeaderSize + n * kTriangleSize == bytes.size()) return readBinary(path, bytes, n);
    }
    if (startsWithSolid(bytes) && looksLikeText(bytes)) return readAscii(path, bytes);
    if (bytes.empty()) throw IoError(path, "the file is empty, expected an STL mesh");
    if (bytes.size() < kHeaderSize) {
        throw IoError(path, FileLocation::atByte(bytes.size()),
                      "the file is too short for a binary STL (84 bytes at least) and is not ascii STL (no 'solid')");
    }
    const std::uint64_t n = loadScalar<std::uint32_t>(bytes.data() + 80, needsSwap(true));
    const std::uint64_t expected = kHeaderSize + n * kTriangleSize;
    const std::uint64_t whole = (bytes.size() - kHeaderSize) / kTriangleSize;
    throw IoError(path, FileLocation::atByte(std::min<std::uint64_t>(expected, kHeaderSize + whole * kTriangleSize)),
                  "binary STL: the header promises " + std::to_string(n) + " triangles (" + std::to_string(expected) +
                      " bytes), but the file has " + std::to_string(bytes.size()) + " bytes (" + std::to_string(whole) +
                      " whole triangles)");
}

void writeStl(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options) {
    validateForWrite(mesh, options);
    const PointCloud& v = mesh.vertices;
    AtomicFileWriter file(path, options.syncToDisk);
    if (options.encoding == Encoding::Ascii) {
        TextOut out(file, options.precision);
        out.put("solid lithoscan\n");
        for (const Triangle& t : mesh.triangles) {
            const Eigen::Vector3f n = facetNormal(v, t);
            out.put("  facet normal ").number(n.x()).put(' ').number(n.y()).put(' ').number(n.z()).put("\n    outer loop\n");
            for (std::uint32_t i : t) {
                out.put("      vertex ").number(v.xs()[i]).put(' ').number(v.ys()[i]).put(' ').number(v.zs()[i]).put('\n');
            }
            out.put("    endloop\n  endfacet\n");
        }
        out.put("endsolid lithoscan\n");
        file.commit();
        return;
    }
    if (mesh.triangles.size() > 0xffffffffull) throw IoError(path, "more triangles than binary STL can count (2^32 - 1)");
    char header[kHeaderSize] = {};
    // The header must not begin with "solid", or readers that trust it take the file for ascii.
    std::string_view text = "binary STL written by Lithoscan";
    if (!options.comments.empty() && !options.comments.front().starts_with("solid")) text = options.comments.front();
    std::memcpy(header, text.data(), std::min<std::size_t>(text.size(), 80));
    const bool swap = needsSwap(true);
    storeScalar(header + 80, static_cast<std::uint32_t>(mesh.triangles.size()), swap);
    file.write(header, kHeaderSize);
    const std::size_t perBlock = AtomicFileWriter::kBufferSize / 2 / kTriangleSize;
    for (std::size_t first = 0; first < mesh.triangles.size(); first += perBlock) {
        const std::size_t n = std::min(perBlock, mesh.triangles.size() - first);
        char* p = file.reserve(n * kTriangleSize);
        for (std::size_t f = first; f < first + n; ++f, p += kTriangleSize) {
            const Triangle& t = mesh.triangles[f];
            const Eigen::Vector3f nrm = facetNormal(v, t);
            for (int k = 0; k < 3; ++k) storeScalar(p + 4 * k, nrm[k], swap);
            for (int c = 0; c < 3; ++c) {
                storeScalar(p + 12 + 12 * c, v.xs()[t[c]], swap);
                storeScalar(p + 16 + 12 * c, v.ys()[t[c]], swap);
                storeScalar(p + 20 + 12 * c, v.zs()[t[c]], swap);
            }
            storeScalar(p + 48, std::uint16_t{0}, swap);
        }
        file.advance(n * kTriangleSize);
    }
    file.commit();
}

}  // namespace lithoscan::io
