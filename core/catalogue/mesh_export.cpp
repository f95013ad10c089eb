// exportLabelledMesh (mesh_export.h): the format by extension, the checks every format relies
// on, the text of the metadata and the legend, and the two formats that core/io writes for us:
//   PLY (Greg Turk, "The PLY Polygon File Format", 1994): core/io's binary little-endian writer
//   with the face element's `int label` and `uchar red green blue`, and "comment" lines for the
//   metadata and the legend (the format allows comments anywhere in the header; readers that
//   do not know them skip them, and extra face properties are skipped the same way).
//   STL (3D Systems, "StereoLithography Interface Specification", 1989): core/io's binary
//   writer, whose 80-byte header, free text by the specification, names the inventory number.
// OBJ, OFF and glTF live in export_obj.cpp, export_off.cpp and export_gltf.cpp.
#include "catalogue/mesh_export.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <numeric>

#include "base/error.h"
#include "catalogue/export_formats.h"
#include "io/formats.h"
#include "io/mesh_io.h"

namespace lithoscan::cat {
namespace {

constexpr std::string_view kPrefix = "lithoscan ";
constexpr std::string_view kLabelPrefix = "lithoscan label ";

std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

void checkMetadataKey(const std::string& key) {
    const bool bad = key.empty() || std::any_of(key.begin(), key.end(), [](unsigned char c) {
                         return c <= 0x20 || c == 0x7f || c == ':';
                     });
    if (bad) {
        throw InvalidArgument("cannot export: metadata key '" + escapeValue(key) +
                              "' must be non-empty and hold no blank, control character or ':'");
    }
}

// What every format relies on, checked before any file is touched.
void checkMesh(const IndexedMesh& mesh) {
    const PointCloud& v = mesh.vertices;
    const std::size_t n = v.size();
    if (v.ys().size() != n || v.zs().size() != n) throw InvalidArgument("cannot export: coordinate arrays of different lengths");
    if (v.hasNormals() && (v.nxs().size() != n || v.nys().size() != n || v.nzs().size() != n)) {
        throw InvalidArgument("cannot export: " + std::to_string(n) + " vertices but normals of another count");
    }
    if (mesh.hasFaceLabels() && mesh.faceLabels.size() != mesh.triangles.size()) {
        throw InvalidArgument("cannot export: " + std::to_string(mesh.faceLabels.size()) + " face labels for " +
                              std::to_string(mesh.triangles.size()) + " triangles");
    }
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        for (std::uint32_t i : mesh.triangles[f]) {
            if (i >= n) {
                throw InvalidArgument("cannot export: triangle " + std::to_string(f) + " refers to vertex " +
                                      std::to_string(i) + " of " + std::to_string(n));
            }
        }
    }
}

bool parseInt(std::string_view text, long long& out) {
    const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
    return ec == std::errc() && p == text.data() + text.size();
}

// "key=value" with the expected key; the value's text in `out`.
bool takeField(std::string_view& rest, std::string_view key, std::string_view& out) {
    if (!rest.starts_with(key) || rest.size() <= key.size() || rest[key.size()] != '=') return false;
    rest.remove_prefix(key.size() + 1);
    const std::size_t space = rest.find(' ');
    out = rest.substr(0, space);
    rest = space == std::string_view::npos ? std::string_view() : rest.substr(space + 1);
    return true;
}

std::optional<LabelDef> parseLegendComment(std::string_view line) {
    if (!line.starts_with(kLabelPrefix)) return std::nullopt;
    std::string_view rest = line.substr(kLabelPrefix.size());
    const std::size_t s1 = rest.find(' ');
    if (s1 == std::string_view::npos) return std::nullopt;
    long long value = 0, scar = 0, order = 0;
    if (!parseInt(rest.substr(0, s1), value) || value < INT32_MIN || value > INT32_MAX) return std::nullopt;
    rest.remove_prefix(s1 + 1);
    const std::size_t s2 = rest.find(' ');
    if (s2 == std::string_view::npos) return std::nullopt;
    const std::optional<LabelClass> cls = labelClassFromKey(rest.substr(0, s2));
    if (!cls) return std::nullopt;
    rest.remove_prefix(s2 + 1);
    std::string_view scarText, orderText, colourText;
    if (!takeField(rest, "scar", scarText) || !takeField(rest, "order", orderText) ||
        !takeField(rest, "colour", colourText) || !rest.starts_with("name=")) {
        return std::nullopt;
    }
    if (!parseInt(scarText, scar) || !parseInt(orderText, order) || colourText.size() != 7 || colourText[0] != '#') {
        return std::nullopt;
    }
    std::uint32_t colour = 0;
    const auto [p, ec] = std::from_chars(colourText.data() + 1, colourText.data() + 7, colour, 16);
    if (ec != std::errc() || p != colourText.data() + 7) return std::nullopt;
    LabelDef d;
    d.value = static_cast<std::int32_t>(value);
    d.cls = *cls;
    d.scarNumber = static_cast<int>(scar);
    d.removalOrder = static_cast<int>(order);
    d.colour = colour;
    d.name = unescapeValue(rest.substr(5));
    return d;
}

}  // namespace

// ---- formats and the entry point -----------------------------------------------------------

std::optional<ExportFormat> exportFormatFromPath(const std::filesystem::path& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".ply") return ExportFormat::Ply;
    if (ext == ".obj") return ExportFormat::Obj;
    if (ext == ".stl") return ExportFormat::Stl;
    if (ext == ".off") return ExportFormat::Off;
    if (ext == ".glb") return ExportFormat::Glb;
    return std::nullopt;
}

const char* exportFormatName(ExportFormat format) noexcept {
    switch (format) {
        case ExportFormat::Ply: return "PLY";
        case ExportFormat::Obj: return "OBJ";
        case ExportFormat::Stl: return "STL";
        case ExportFormat::Off: return "OFF";
        case ExportFormat::Glb: return "glTF binary";
    }
    return "?";
}

void exportLabelledMesh(const std::filesystem::path& path, const IndexedMesh& mesh, const Legend& legend,
                        const MetadataFields& metadata) {
    const std::optional<ExportFormat> format = exportFormatFromPath(path);
    if (!format) {
        throw IoError(path, "cannot export to '" + path.extension().string() +
                                "': the labelled-mesh formats are .ply, .obj, .stl, .off and .glb");
    }
    checkMesh(mesh);
    for (const auto& field : metadata) checkMetadataKey(field.first);
    const detail::ExportJob job{path, mesh, legend, metadata};
    switch (*format) {
        case ExportFormat::Ply: return detail::writePlyExport(job);
        case ExportFormat::Obj: return detail::writeObjExport(job);
        case ExportFormat::Stl: return detail::writeStlExport(job);
        case ExportFormat::Off: return detail::writeOffExport(job);
        case ExportFormat::Glb: return detail::writeGlbExport(job);
    }
}

// ---- text of the metadata and the legend ---------------------------------------------------

std::string escapeValue(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        if (c == '\\') out += "\\\\";
        else if (c == '\n') out += "\\n";
        else if (c == '\r') out += "\\r";
        else out += c;
    }
    return out;
}

std::string unescapeValue(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '\\' || i + 1 == text.size()) {
            out += text[i];
            continue;
        }
        const char next = text[++i];
        out += next == 'n' ? '\n' : next == 'r' ? '\r' : next;
    }
    return out;
}

std::string plyMetadataComment(std::string_view key, std::string_view value) {
    return std::string(kPrefix) + std::string(key) + ": " + escapeValue(value);
}

std::string plyLegendComment(const LabelDef& label) {
    return std::string(kLabelPrefix) + std::to_string(label.value) + " " + std::string(labelClassKey(label.cls)) +
           " scar=" + std::to_string(label.scarNumber) + " order=" + std::to_string(label.removalOrder) +
           " colour=" + detail::colourHex(label.colour) + " name=" + escapeValue(label.name);
}

MetadataFields metadataFromPlyComments(const std::vector<std::string>& comments) {
    MetadataFields fields;
    for (const std::string& c : comments) {
        if (!c.starts_with(kPrefix)) continue;
        const std::string_view rest = std::string_view(c).substr(kPrefix.size());
        const std::size_t colon = rest.find(": ");
        // A key holds no blank, so a legend line ("label 3 ...") never reads as one.
        if (colon == std::string_view::npos || colon == 0 || rest.substr(0, colon).find(' ') != std::string_view::npos) continue;
        fields.emplace_back(std::string(rest.substr(0, colon)), unescapeValue(rest.substr(colon + 2)));
    }
    return fields;
}

Legend legendFromPlyComments(const std::vector<std::string>& comments) {
    Legend legend;
    for (const std::string& c : comments) {
        if (std::optional<LabelDef> d = parseLegendComment(c)) legend.push_back(std::move(*d));
    }
    return legend;
}

LabelDef describedLabel(const Legend& legend, std::int32_t value) {
    if (const LabelDef* d = findLabel(legend, value)) return *d;
    return defaultLegend({value}).front();
}

// ---- shared pieces of the writers ----------------------------------------------------------

namespace detail {

std::int32_t faceLabel(const IndexedMesh& mesh, std::size_t f) noexcept {
    return mesh.hasFaceLabels() ? mesh.faceLabels[f] : kLabelNone;
}

LabelGroups groupFacesByLabel(const IndexedMesh& mesh) {
    LabelGroups g;
    g.faces.resize(mesh.triangles.size());
    std::iota(g.faces.begin(), g.faces.end(), 0u);
    std::stable_sort(g.faces.begin(), g.faces.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return faceLabel(mesh, a) < faceLabel(mesh, b); });
    for (std::size_t k = 0; k < g.faces.size(); ++k) {
        const std::int32_t v = faceLabel(mesh, g.faces[k]);
        if (g.values.empty() || g.values.back() != v) {
            g.values.push_back(v);
            g.firstFace.push_back(k);
        }
    }
    g.firstFace.push_back(g.faces.size());
    return g;
}

std::array<std::uint8_t, 3> colourBytes(std::uint32_t rgb) noexcept {
    return {static_cast<std::uint8_t>((rgb >> 16) & 0xff), static_cast<std::uint8_t>((rgb >> 8) & 0xff),
            static_cast<std::uint8_t>(rgb & 0xff)};
}

std::string colourHex(std::uint32_t rgb) {
    static constexpr char hex[] = "0123456789abcdef";
    std::string s = "#";
    for (int shift = 20; shift >= 0; shift -= 4) s += hex[(rgb >> shift) & 0xf];
    return s;
}

Legend exportedLegend(const Legend& legend, const LabelGroups& groups) {
    Legend out = legend;
    for (std::int32_t v : groups.values) {
        if (!findLabel(legend, v)) out.push_back(describedLabel(legend, v));
    }
    return out;
}

const std::string* findField(const MetadataFields& metadata, std::string_view key) noexcept {
    for (const auto& [k, v] : metadata)
        if (k == key) return &v;
    return nullptr;
}

void writePlyExport(const ExportJob& job) {
    const IndexedMesh& mesh = job.mesh;
    WriteOptions options;
    for (const auto& [key, value] : job.metadata) options.comments.push_back(plyMetadataComment(key, value));
    for (const LabelDef& d : exportedLegend(job.legend, groupFacesByLabel(mesh))) {
        options.comments.push_back(plyLegendComment(d));
    }
    // Face colours only for a labelled mesh: an unlabelled scan keeps its vertex colours alone.
    std::vector<Rgb> faceColors;
    if (mesh.hasFaceLabels()) {
        faceColors.reserve(mesh.faceLabels.size());
        for (std::int32_t label : mesh.faceLabels) faceColors.push_back(colourBytes(labelColour(job.legend, label)));
    }
    io::writePly(job.path, io::MeshView{mesh.vertices, mesh.triangles, mesh.faceLabels, faceColors}, options);
}

void writeStlExport(const ExportJob& job) {
    if (job.mesh.triangles.empty()) {
        throw IoError(job.path, "STL holds triangles only, and the mesh has none");
    }
    WriteOptions options;
    if (const std::string* inventory = findField(job.metadata, "inventory")) {
        // One line of at most 80 bytes: the header is fixed-size free text.
        std::string header = "Lithoscan " + escapeValue(*inventory);
        header.resize(std::min<std::size_t>(header.size(), 80));
        options.comments.push_back(std::move(header));
    }
    lithoscan::writeMesh(job.path, job.mesh, options);
}

}  // namespace detail
}  // namespace lithoscan::cat
