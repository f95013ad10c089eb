// Wavefront OBJ (the "Object Files (.obj)" appendix B1 of the Advanced Visualizer manual):
// "v x y z [w]" (with "v x y z r g b", the vertex colour extension MeshLab and CloudCompare
// write), "vn", and "f" with corners "v", "v/vt", "v//vn" or "v/vt/vn"; negative indices count
// back from the latest vertex. Polygons are fanned into triangles. Normals belong to face corners
// in OBJ; a vertex takes the normal its corners name (the last one wins), or, when no face names
// normals and there are as many "vn" as "v", the normal with its own index. Texture
// coordinates, groups, smoothing groups, materials and the free-form statements are read past.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "io/atomic_file.h"
#include "io/file_bytes.h"
#include "io/formats.h"
#include "io/text_output.h"
#include "io/text_scanner.h"

namespace lithoscan::io {
namespace {

// Statements of the OBJ specification that carry nothing a triangle mesh keeps.
bool isIgnoredStatement(std::string_view k) noexcept {
    static constexpr std::array<std::string_view, 31> kIgnored{
        "vt", "vp", "g", "o", "s", "usemtl", "mtllib", "l", "p", "cstype", "deg", "bmat", "step", "curv", "curv2",
        "surf", "parm", "trim", "hole", "scrv", "sp", "end", "con", "mg", "bevel", "c_interp", "d_interp", "lod",
        "shadow_obj", "trace_obj", "maplib"};
    for (std::string_view i : kIgnored) {
        if (i == k) return true;
    }
    return k == "usemap" || k == "ctech" || k == "stech";
}

// The greatest 0-based index a statement used, remembered with its line so that an index past
// the end (checked once the file is read, since OBJ does not forbid forward references) is
// reported where it was written.
struct MaxIndex {
    std::int64_t value = -1;
    std::uint64_t line = 0;
    void note(std::int64_t v, std::uint64_t l) noexcept {
        if (v > value) { value = v; line = l; }
    }
};

class ObjReader {
public:
    ObjReader(const std::filesystem::path& path, std::string_view text) : scan_(text, path) {}

    IndexedMesh read() {
        std::string_view line;
        while (scan_.nextLine(line)) {
            const std::size_t hash = line.find('#');
            Tokenizer tokens(hash == std::string_view::npos ? line : line.substr(0, hash));
            std::string_view keyword;
            if (!tokens.next(keyword)) continue;
            if (keyword == "v") vertex(tokens);
            else if (keyword == "vn") normal(tokens);
            else if (keyword == "f") face(tokens);
            else if (!isIgnoredStatement(keyword)) scan_.fail("unknown OBJ statement " + quoteToken(keyword));
        }
        return finish();
    }

private:
    float number(std::string_view token) const {
        float v;
        if (!parseFloat(token, v)) scan_.fail("expected a number, found " + quoteToken(token));
        if (!std::isfinite(v)) scan_.fail("expected a finite number, found " + quoteToken(token));
        return v;
    }

    void vertex(Tokenizer& tokens) {
        std::string_view t[7];
        int n = 0;
        while (n < 7 && tokens.next(t[n])) ++n;
        if ((n != 3 && n != 4 && n != 6) || !tokens.atEnd()) {
            scan_.fail("expected 'v x y z', 'v x y z w' or 'v x y z r g b', found " + (tokens.atEnd() ? std::to_string(n) : "more") + " values");
        }
        x_.push_back(number(t[0]));
        y_.push_back(number(t[1]));
        z_.push_back(number(t[2]));
        if (n == 4) (void)number(t[3]);
        if (n == 6) {
            if (colors_.empty() && x_.size() > 1) colors_.resize(x_.size() - 1, Rgb{0, 0, 0});
            Rgb c;
            for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::lround(std::clamp(number(t[3 + k]), 0.f, 1.f) * 255.f));
            colors_.push_back(c);
        } else if (!colors_.empty()) {
            colors_.push_back(Rgb{0, 0, 0});
        }
    }

    void normal(Tokenizer& tokens) {
        std::string_view t[3];
        int n = 0;
        while (n < 3 && tokens.next(t[n])) ++n;
        if (n != 3 || !tokens.atEnd()) scan_.fail("expected 'vn nx ny nz'");
        normals_.push_back({number(t[0]), number(t[1]), number(t[2])});
    }

    // An index as written (1-based, or negative from the end) to 0-based.
    std::int64_t resolve(std::string_view token, std::size_t count, const char* what, MaxIndex& max) const {
        std::int64_t i;
        if (!parseInteger(token, i)) scan_.fail(std::string("expected a ") + what + " index, found " + quoteToken(token));
        if (i == 0) scan_.fail(std::string(what) + " index 0: OBJ indices start at 1");
        if (i < 0) {
            if (static_cast<std::uint64_t>(-i) > count) {
                scan_.fail(std::string(what) + " index " + std::to_string(i) + " reaches before the first " + what +
                           " (only " + std::to_string(count) + " so far)");
            }
            return static_cast<std::int64_t>(count) + i;
        }
        max.note(i - 1, scan_.lineNumber());
        return i - 1;
    }

    void face(Tokenizer& tokens) {
        std::string_view corner;
        int k = 0;
        std::uint32_t first = 0, previous = 0;
        while (tokens.next(corner)) {
            // "v", "v/vt", "v//vn" or "v/vt/vn"
            const std::size_t s1 = corner.find('/');
            const std::string_view v = corner.substr(0, s1);
            const std::int64_t vi = resolve(v, x_.size(), "vertex", maxVertex_);
            if (vi > 0xfffffffe) scan_.fail("vertex index " + std::string(v) + " is beyond what a mesh can index");
            if (s1 != std::string_view::npos) {
                const std::size_t s2 = corner.find('/', s1 + 1);
                if (s2 != std::string_view::npos) {
                    const std::string_view n = corner.substr(s2 + 1);
                    if (n.find('/') != std::string_view::npos) scan_.fail("expected a corner 'v/vt/vn', found " + quoteToken(corner));
                    if (!n.empty()) {
                        const std::int64_t ni = resolve(n, normals_.size(), "normal", maxNormal_);
                        cornerNormals_.push_back({static_cast<std::uint32_t>(vi), static_cast<std::uint64_t>(ni)});
                    }
                }
            }
            const auto index = static_cast<std::uint32_t>(vi);
            if (k == 0) first = index;
            else if (k >= 2) triangles_.push_back({first, previous, index});
            previous = index;
            ++k;
        }
        if (k < 3) scan_.fail("a face with " + std::to_string(k) + " vertices, expected at least 3");
    }

    IndexedMesh finish() {
        if (maxVertex_.value >= static_cast<std::int64_t>(x_.size())) {
            scan_.failAt(maxVertex_.line, "a face refers to vertex " + std::to_string(maxVertex_.value + 1) +
                                             ", but the file has " + std::to_string(x_.size()) + " vertices");
        }
        if (maxNormal_.value >= static_cast<std::int64_t>(normals_.size())) {
            scan_.failAt(maxNormal_.line, "a face refers to normal " + std::to_string(maxNormal_.value + 1) +
                                             ", but the file has " + std::to_string(normals_.size()) + " normals");
        }
        IndexedMesh mesh;
        PointCloud& cloud = mesh.vertices;
        const std::size_t n = x_.size();
        if (!colors_.empty()) cloud.enableColors();
        const bool pairByIndex = cornerNormals_.empty() && !normals_.empty() && normals_.size() == n;
        if (!cornerNormals_.empty() || pairByIndex) cloud.enableNormals();
        cloud.xs() = std::move(x_);
        cloud.ys() = std::move(y_);
        cloud.zs() = std::move(z_);
        if (!colors_.empty()) cloud.colors() = std::move(colors_);
        if (cloud.hasNormals()) {
            cloud.nxs().assign(n, 0.f);
            cloud.nys().assign(n, 0.f);
            cloud.nzs().assign(n, 0.f);
            auto set = [&](std::size_t v, const std::array<float, 3>& nrm) { cloud.setNormal(v, {nrm[0], nrm[1], nrm[2]}); };
            if (pairByIndex) {
                for (std::size_t i = 0; i < n; ++i) set(i, normals_[i]);
            }
            for (const auto& [v, ni] : cornerNormals_) set(v, normals_[ni]);
        }
        mesh.triangles = std::move(triangles_);
        return mesh;
    }

    TextScanner scan_;
    std::vector<float> x_, y_, z_;
    std::vector<Rgb> colors_;
    std::vector<std::array<float, 3>> normals_;
    std::vector<std::pair<std::uint32_t, std::uint64_t>> cornerNormals_;  // vertex, normal
    std::vector<Triangle> triangles_;
    MaxIndex maxVertex_, maxNormal_;
};

}  // namespace

IndexedMesh readObj(const std::filesystem::path& path) {
    const FileBytes bytes = readWholeFile(path);
    return ObjReader(path, bytes.view()).read();
}

void writeObj(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options) {
    validateForWrite(mesh, options);
    const PointCloud& v = mesh.vertices;
    const bool normals = options.writeNormals && v.hasNormals();
    const bool colors = options.writeColors && v.hasColors();
    AtomicFileWriter file(path, options.syncToDisk);
    TextOut out(file, options.precision);
    out.put("# written by Lithoscan\n");
    for (std::size_t i = 0; i < v.size(); ++i) {
        out.put("v ").number(v.xs()[i]).put(' ').number(v.ys()[i]).put(' ').number(v.zs()[i]);
        if (colors) {
            const Rgb& c = v.colors()[i];
            // 1/255 steps printed with 9 digits come back to the same byte.
            out.put(' ').number(c[0] / 255.f).put(' ').number(c[1] / 255.f).put(' ').number(c[2] / 255.f);
        }
        out.put('\n');
    }
    if (normals) {
        for (std::size_t i = 0; i < v.size(); ++i) {
            out.put("vn ").number(v.nxs()[i]).put(' ').number(v.nys()[i]).put(' ').number(v.nzs()[i]).put('\n');
        }
    }
    for (const Triangle& t : mesh.triangles) {
        out.put('f');
        for (std::uint32_t i : t) {
            out.put(' ').integer(std::int64_t{i} + 1);
            if (normals) out.put("//").integer(std::int64_t{i} + 1);
        }
        out.put('\n');
    }
    file.commit();
}

}  // namespace lithoscan::io
