// OFF (Geomview's Object File Format, "OFF Files" in the Geomview manual, section 4.2.1):
// a keyword line "[ST][C][N]OFF", counts "vertices faces edges", then one vertex per line
// ("x y z", then "nx ny nz" with N, "r g b [a]" with C, "s t" with ST) and one polygon per line
// ("n i0 ... i(n-1)", optionally followed by a face colour). '#' starts a comment. Polygons are
// fanned into triangles. The 4OFF/nOFF dimensions and the BINARY variant are refused with a
// clear message rather than misread.
#include <algorithm>
#include <cmath>
#include <string>

#include "io/atomic_file.h"
#include "io/file_bytes.h"
#include "io/formats.h"
#include "io/memory_hint.h"
#include "io/text_output.h"
#include "io/text_scanner.h"

namespace lithoscan::io {
namespace {

struct OffKind {
    bool textures = false, colors = false, normals = false;
};

std::string_view withoutComment(std::string_view line) noexcept {
    const std::size_t hash = line.find('#');
    return hash == std::string_view::npos ? line : line.substr(0, hash);
}

// The next line with content (comments and blank lines skipped); false at the end.
bool nextContentLine(TextScanner& scan, std::string_view& line) {
    while (scan.nextLine(line)) {
        line = withoutComment(line);
        if (!Tokenizer(line).atEnd()) return true;
    }
    return false;
}

bool parseKeyword(std::string_view word, OffKind& kind, const TextScanner& scan) {
    std::string_view w = word;
    if (w.starts_with("ST")) { kind.textures = true; w.remove_prefix(2); }
    if (w.starts_with("C")) { kind.colors = true; w.remove_prefix(1); }
    if (w.starts_with("N")) { kind.normals = true; w.remove_prefix(1); }
    if (w.starts_with("4") || w.starts_with("n")) {
        if (w.ends_with("OFF")) scan.fail("the " + quoteToken(word) + " variant (4D or nD vertices) is not supported");
    }
    return w == "OFF";
}

std::uint64_t parseCount(std::string_view token, const char* what, const TextScanner& scan) {
    std::int64_t n;
    if (!parseInteger(token, n) || n < 0) scan.fail(std::string("expected the number of ") + what + ", found " + quoteToken(token));
    return static_cast<std::uint64_t>(n);
}

float parseCoordinate(std::string_view token, const TextScanner& scan) {
    float v;
    if (!parseFloat(token, v)) scan.fail("expected a number, found " + quoteToken(token));
    if (!std::isfinite(v)) scan.fail("expected a finite number, found " + quoteToken(token));
    return v;
}

// OFF colours are integers 0-255 or floats 0-1; a component with a point or exponent is a float.
std::uint8_t parseColor(std::string_view token, const TextScanner& scan) {
    double v;
    if (!parseFloat(token, v) || !std::isfinite(v)) scan.fail("expected a colour component, found " + quoteToken(token));
    if (token.find_first_of(".eE") != std::string_view::npos) v *= 255.0;
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
}

}  // namespace

IndexedMesh readOff(const std::filesystem::path& path) {
    const FileBytes bytes = readWholeFile(path);
    TextScanner scan(bytes.view(), path);
    std::string_view line;
    if (!nextContentLine(scan, line)) throw IoError(path, FileLocation::atLine(1), "the file is empty, expected an 'OFF' header");
    Tokenizer header(line);
    std::string_view word;
    header.next(word);
    OffKind kind;
    if (!parseKeyword(word, kind, scan)) scan.fail("expected an OFF keyword ('OFF', 'COFF', 'NOFF', ...), found " + quoteToken(word));
    std::string_view counts[3];
    int nCounts = 0;
    while (nCounts < 3 && header.next(counts[nCounts])) {
        if (counts[nCounts] == "BINARY") scan.fail("binary OFF is not supported; save the mesh as ascii OFF or PLY");
        ++nCounts;
    }
    if (nCounts == 0) {  // the usual case: the counts on a line of their own
        if (!nextContentLine(scan, line)) scan.fail("the file ends before the vertex and face counts");
        Tokenizer tokens(line);
        while (nCounts < 3 && tokens.next(counts[nCounts])) ++nCounts;
        if (!tokens.atEnd()) scan.fail("expected 'vertices faces edges', found more values");
    } else if (!header.atEnd()) {
        scan.fail("expected 'vertices faces edges' after the keyword, found more values");
    }
    if (nCounts < 2) scan.fail("expected the counts 'vertices faces edges'");
    const std::uint64_t nv = parseCount(counts[0], "vertices", scan);
    const std::uint64_t nf = parseCount(counts[1], "faces", scan);
    if (nCounts == 3) (void)parseCount(counts[2], "edges", scan);
    // "0 0 0\n" and "3 0 1 2\n" are the shortest lines; more than fits is a damaged count.
    if (nv > 0xffffffffull || nv > scan.remainingBytes() / 6 + 1 || nf > scan.remainingBytes() / 8 + 1) {
        scan.fail("the counts " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces cannot fit in the " +
                  std::to_string(scan.remainingBytes()) + " bytes that follow");
    }

    IndexedMesh mesh;
    PointCloud& cloud = mesh.vertices;
    if (kind.normals) cloud.enableNormals();
    if (kind.colors) cloud.enableColors();
    resizeCloud(cloud, nv);
    const int base = 3 + (kind.normals ? 3 : 0) + (kind.textures ? 2 : 0);
    for (std::uint64_t i = 0; i < nv; ++i) {
        if (!nextContentLine(scan, line)) {
            throw IoError(path, FileLocation::atLine(scan.lineNumber() + 1),
                          "the file ends before vertex " + std::to_string(i) + " of " + std::to_string(nv));
        }
        Tokenizer tokens(line);
        std::string_view t[11];
        int n = 0;
        while (n < 11 && tokens.next(t[n])) ++n;
        const bool countOk = kind.colors ? (n == base + 3 || n == base + 4) : n == base;
        if (!countOk || !tokens.atEnd()) {
            scan.fail("vertex " + std::to_string(i) + ": expected " + std::to_string(base) +
                      (kind.colors ? " numbers and a colour of 3 or 4 components" : " numbers") + ", found " +
                      (tokens.atEnd() ? std::to_string(n) : "more"));
        }
        cloud.setPosition(i, {parseCoordinate(t[0], scan), parseCoordinate(t[1], scan), parseCoordinate(t[2], scan)});
        int k = 3;
        if (kind.normals) {
            cloud.setNormal(i, {parseCoordinate(t[3], scan), parseCoordinate(t[4], scan), parseCoordinate(t[5], scan)});
            k = 6;
        }
        if (kind.colors) cloud.colors()[i] = {parseColor(t[k], scan), parseColor(t[k + 1], scan), parseColor(t[k + 2], scan)};
        for (int j = k + (kind.colors ? 3 : 0); j < n; ++j) (void)parseCoordinate(t[j], scan);  // alpha, s t
    }

    mesh.triangles.reserve(nf);
    for (std::uint64_t f = 0; f < nf; ++f) {
        if (!nextContentLine(scan, line)) {
            throw IoError(path, FileLocation::atLine(scan.lineNumber() + 1),
                          "the file ends before face " + std::to_string(f) + " of " + std::to_string(nf));
        }
        Tokenizer tokens(line);
        std::string_view token;
        tokens.next(token);
        std::int64_t corners;
        if (!parseInteger(token, corners) || corners < 3) {
            scan.fail("face " + std::to_string(f) + ": expected a vertex count of at least 3, found " + quoteToken(token));
        }
        std::uint32_t first = 0, previous = 0;
        for (std::int64_t k = 0; k < corners; ++k) {
            std::int64_t index;
            if (!tokens.next(token)) {
                scan.fail("face " + std::to_string(f) + ": expected " + std::to_string(corners) + " vertex indices, found " + std::to_string(k));
            }
            if (!parseInteger(token, index)) scan.fail("face " + std::to_string(f) + ": expected a vertex index, found " + quoteToken(token));
            if (index < 0 || static_cast<std::uint64_t>(index) >= nv) {
                scan.fail("face " + std::to_string(f) + " refers to vertex " + std::to_string(index) + ", but there are " +
                          std::to_string(nv) + " vertices (indices 0 to " + std::to_string(static_cast<std::int64_t>(nv) - 1) + ")");
            }
            const auto v = static_cast<std::uint32_t>(index);
            if (k == 0) first = v;
            else if (k >= 2) mesh.triangles.push_back({first, previous, v});
            previous = v;
        }
        // What follows the indices can only be a face colour (3 or 4 components).
        int extra = 0;
        while (tokens.next(token)) {
            double ignored;
            if (!parseFloat(token, ignored)) scan.fail("face " + std::to_string(f) + ": unexpected " + quoteToken(token) + " after the vertex indices");
            ++extra;
        }
        if (extra != 0 && extra != 1 && extra != 3 && extra != 4) {
            scan.fail("face " + std::to_string(f) + ": " + std::to_string(extra) +
                      " values after the vertex indices; expected none or a colour (more indices than the count?)");
        }
    }
    if (nextContentLine(scan, line)) {
        scan.fail("data after the " + std::to_string(nf) + " faces the header declares, starting with " + quoteToken(line) +
                  " (are the counts too small?)");
    }
    return mesh;
}

void writeOff(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options) {
    validateForWrite(mesh, options);
    const PointCloud& v = mesh.vertices;
    const bool normals = options.writeNormals && v.hasNormals();
    const bool colors = options.writeColors && v.hasColors();
    AtomicFileWriter file(path, options.syncToDisk);
    TextOut out(file, options.precision);
    out.put(colors ? "C" : "").put(normals ? "N" : "").put("OFF\n");
    out.integer(static_cast<std::int64_t>(v.size())).put(' ').integer(static_cast<std::int64_t>(mesh.triangles.size())).put(" 0\n");
    for (std::size_t i = 0; i < v.size(); ++i) {
        out.number(v.xs()[i]).put(' ').number(v.ys()[i]).put(' ').number(v.zs()[i]);
        if (normals) out.put(' ').number(v.nxs()[i]).put(' ').number(v.nys()[i]).put(' ').number(v.nzs()[i]);
        if (colors) {
            const Rgb& c = v.colors()[i];
            out.put(' ').integer(c[0]).put(' ').integer(c[1]).put(' ').integer(c[2]).put(" 255");
        }
        out.put('\n');
    }
    for (const Triangle& t : mesh.triangles) {
        out.put("3 ").integer(t[0]).put(' ').integer(t[1]).put(' ').integer(t[2]).put('\n');
    }
    file.commit();
}

}  // namespace lithoscan::io
