// exportLabelledMesh (core/catalogue/mesh_export.h): every format is read back by assimp, a
// reader independent of ours, for its vertex and face counts, positions, and (OBJ, glTF) the
// material colour of every face, which must be its label's colour; glTF also for its scale to
// metres and its JSON (alignment, byte lengths, min/max, extras). PLY is also read back by
// core/io, which must give every face its label exactly, and its comments must give back the
// metadata and the legend.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "catalogue/mesh_export.h"
#include "io/mesh_io.h"
#include "io/ply_comments.h"
#include "synthetic/stone_tool.h"
#include "test_support.h"

using namespace lithoscan;
using namespace lithoscan::cat;

namespace {

// ---- the meshes ----------------------------------------------------------------------------

// (a) A synthetic handaxe: a closed mesh whose faces carry the ids of the scars that made them.
IndexedMesh stoneTool() {
    synth::ToolOptions o;
    o.type = synth::ToolType::Handaxe;
    o.seed = 3;
    o.targetEdge = 2.5;
    return std::move(synth::makeStoneTool(o).mesh);
}

// (b) Faces that share no vertex, with labels of every kind, the extremes of int32 among them.
IndexedMesh scatteredFaces(bool normals) {
    std::mt19937 rng(20260114);
    std::uniform_real_distribution<float> coord(-80.f, 80.f);
    const std::int32_t values[] = {INT32_MIN, -1000000, -7, -1, 0, 1, 2, 13, 1000000, INT32_MAX};
    std::uniform_int_distribution<int> pick(0, 9);
    IndexedMesh m;
    if (normals) m.vertices.enableNormals();
    for (std::uint32_t f = 0; f < 90; ++f) {
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector3f p(coord(rng), coord(rng), coord(rng));
            if (normals) m.vertices.addPoint(p, Eigen::Vector3f(p.x(), p.y(), p.z() + 200.f).normalized());
            else m.vertices.addPoint(p);
        }
        m.triangles.push_back({3 * f, 3 * f + 1, 3 * f + 2});
        // Every value at least once, then at random.
        m.faceLabels.push_back(f < 10 ? values[f] : values[pick(rng)]);
    }
    return m;
}

// (c) A wavy grid without labels.
IndexedMesh unlabelledGrid() {
    IndexedMesh m;
    const int n = 7;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) m.vertices.addPoint({1.3f * i - 4.1f, 0.77f * j + 0.013f, 0.3f * std::sin(0.9f * i + 0.4f * j)});
    for (int i = 0; i + 1 < n; ++i) {
        for (int j = 0; j + 1 < n; ++j) {
            const auto a = static_cast<std::uint32_t>(i * n + j), b = a + 1, c = a + n, d = c + 1;
            m.triangles.push_back({a, c, d});
            m.triangles.push_back({a, d, b});
        }
    }
    return m;
}

// A legend with own colours for some values, names that need escaping, and one entry no face uses.
Legend testLegend() {
    Legend legend = defaultLegend({0, -1, 1, 2});
    LabelDef ridge;
    ridge.value = 13;
    ridge.cls = LabelClass::Ridge;
    ridge.colour = 0x123456;
    ridge.name = "ridge between 1 and 2:\nsharp \\ clear";
    legend.push_back(ridge);
    LabelDef big;
    big.value = INT32_MAX;
    big.cls = LabelClass::Retouch;
    big.colour = 0xfe0102;
    big.name = "retouch";
    legend.push_back(big);
    LabelDef unused;
    unused.value = 77;
    unused.cls = LabelClass::Break;
    unused.colour = labelClassColour(LabelClass::Break);
    legend.push_back(unused);
    for (LabelDef& d : legend) {
        if (d.value == 2) {
            d.removalOrder = 1;
            d.colour = 0x00ff80;
        }
    }
    return legend;
}

MetadataFields testMetadata() {
    return {{"inventory", "2026-LS-0001"},
            {"site", "Grotte du Renne, layer X"},
            {"note", "two lines:\nfirst \\ second"},
            {"label", "a key that looks like a legend line"}};
}

// ---- reading back ------------------------------------------------------------------------

struct Imported {
    Assimp::Importer importer;  // owns the scene
    const aiScene* scene = nullptr;
};

// assimp with no post-processing but the validation of its own data structure; null and
// assimp's message on failure.
const aiScene* importWithAssimp(const std::filesystem::path& path, Imported& out) {
    out.scene = out.importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
    return out.scene;
}

std::size_t totalFaces(const aiScene* s) {
    std::size_t n = 0;
    for (unsigned m = 0; m < s->mNumMeshes; ++m) n += s->mMeshes[m]->mNumFaces;
    return n;
}

std::string materialName(const aiScene* s, const aiMesh* mesh) {
    aiString name;
    s->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_NAME, name);
    return name.C_Str();
}

aiColor4D diffuse(const aiScene* s, const aiMesh* mesh) {
    aiColor4D c(0, 0, 0, 0);
    EXPECT_EQ(s->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, c), aiReturn_SUCCESS);
    return c;
}

std::int32_t labelOf(const IndexedMesh& m, std::size_t f) { return m.hasFaceLabels() ? m.faceLabels[f] : 0; }

// The input faces of one label, in order (the order of the OBJ group and the glTF primitive).
std::vector<std::size_t> facesWithLabel(const IndexedMesh& m, std::int32_t value) {
    std::vector<std::size_t> faces;
    for (std::size_t f = 0; f < m.triangles.size(); ++f)
        if (labelOf(m, f) == value) faces.push_back(f);
    return faces;
}

// The three corners of an imported face equal those of input face f (exactly for binary
// formats, to a few units in the last place for text, which assimp parses with fast_atof).
void expectSameCorners(const aiMesh* got, unsigned face, const IndexedMesh& m, std::size_t f, bool exact) {
    ASSERT_EQ(got->mFaces[face].mNumIndices, 3u);
    for (int k = 0; k < 3; ++k) {
        const aiVector3D& p = got->mVertices[got->mFaces[face].mIndices[k]];
        const Eigen::Vector3f q = m.vertices.position(m.triangles[f][k]);
        for (int c = 0; c < 3; ++c) {
            if (exact) ASSERT_EQ(p[c], q[c]) << "face " << f << " corner " << k;
            else ASSERT_NEAR(p[c], q[c], 1e-5f * std::max(1.f, std::abs(q[c]))) << "face " << f << " corner " << k;
        }
    }
}

// One imported mesh that keeps the input's face order (PLY, STL, OFF).
void expectFacesInOrder(const aiScene* s, const IndexedMesh& m, bool exact) {
    ASSERT_EQ(s->mNumMeshes, 1u);
    const aiMesh* got = s->mMeshes[0];
    ASSERT_EQ(got->mNumFaces, m.triangles.size());
    for (std::size_t f = 0; f < m.triangles.size(); ++f) expectSameCorners(got, static_cast<unsigned>(f), m, f, exact);
}

// One imported mesh per label (OBJ, glTF): named by its material, its faces those of its label
// in order, its diffuse colour the label's colour (in `toColour`'s space).
template <class ToColour>
void expectFacesByMaterial(const aiScene* s, const IndexedMesh& m, const Legend& legend, bool exact, ToColour toColour) {
    std::set<std::int32_t> expectedValues;
    for (std::size_t f = 0; f < m.triangles.size(); ++f) expectedValues.insert(labelOf(m, f));
    std::set<std::int32_t> seen;
    ASSERT_EQ(totalFaces(s), m.triangles.size());
    for (unsigned i = 0; i < s->mNumMeshes; ++i) {
        const aiMesh* got = s->mMeshes[i];
        const std::string name = materialName(s, got);
        ASSERT_TRUE(name.starts_with("label_")) << name;
        const std::int32_t value = std::stoi(name.substr(6));
        EXPECT_TRUE(seen.insert(value).second) << "label " << value << " in two meshes";
        const std::vector<std::size_t> faces = facesWithLabel(m, value);
        ASSERT_EQ(got->mNumFaces, faces.size()) << "label " << value;
        for (unsigned k = 0; k < got->mNumFaces; ++k) expectSameCorners(got, k, m, faces[k], exact);
        const aiColor4D c = diffuse(s, got);
        const std::uint32_t colour = labelColour(legend, value);
        const double want[3] = {toColour((colour >> 16) & 0xff), toColour((colour >> 8) & 0xff), toColour(colour & 0xff)};
        EXPECT_NEAR(c.r, want[0], 1e-5) << "label " << value;
        EXPECT_NEAR(c.g, want[1], 1e-5) << "label " << value;
        EXPECT_NEAR(c.b, want[2], 1e-5) << "label " << value;
    }
    EXPECT_EQ(seen, expectedValues);
}

double srgbToLinear(std::uint32_t c) {
    const double s = c / 255.0;
    return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

std::string readText(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

std::size_t distinctPositions(const IndexedMesh& m) {
    std::set<std::array<float, 3>> s;
    for (std::size_t i = 0; i < m.vertices.size(); ++i) s.insert({m.vertices.xs()[i], m.vertices.ys()[i], m.vertices.zs()[i]});
    return s.size();
}

// The JSON chunk of a GLB, and the checks of its container (glTF 2.0, 4.4).
nlohmann::json glbJson(const std::string& bytes, std::size_t* binLength) {
    auto u32 = [&](std::size_t at) {
        std::uint32_t v;
        std::memcpy(&v, bytes.data() + at, 4);
        return v;
    };
    EXPECT_EQ(bytes.substr(0, 4), "glTF");
    EXPECT_EQ(u32(4), 2u);
    EXPECT_EQ(u32(8), bytes.size());
    const std::uint32_t jsonLength = u32(12);
    EXPECT_EQ(u32(16), 0x4E4F534Au);  // "JSON"
    EXPECT_EQ(jsonLength % 4, 0u);
    const std::size_t bin = 20 + jsonLength;
    if (bin + 8 > bytes.size()) {
        ADD_FAILURE() << "the JSON chunk's length " << jsonLength << " runs past the file";
        return {};
    }
    EXPECT_EQ(u32(bin + 4), 0x004E4942u);  // "BIN\0"
    *binLength = u32(bin);
    EXPECT_EQ(*binLength % 4, 0u);
    EXPECT_EQ(bin + 8 + *binLength, bytes.size());
    return nlohmann::json::parse(bytes.substr(20, jsonLength));
}

// ---- the checks of each format, on any mesh -----------------------------------------------

void checkPly(const std::filesystem::path& path, const IndexedMesh& m, const Legend& legend, const MetadataFields& meta) {
    // core/io: every label exactly (or none), positions exactly.
    const IndexedMesh back = readMesh(path);
    ASSERT_EQ(back.vertices.size(), m.vertices.size());
    ASSERT_EQ(back.triangles, m.triangles);
    EXPECT_EQ(back.faceLabels, m.faceLabels);
    EXPECT_EQ(back.vertices.xs(), m.vertices.xs());
    EXPECT_EQ(back.vertices.zs(), m.vertices.zs());
    EXPECT_EQ(back.vertices.hasNormals(), m.vertices.hasNormals());
    // Face colours: the label's, one per face; none for an unlabelled mesh.
    const std::vector<Rgb> colours = io::readPlyFaceColors(path);
    if (!m.hasFaceLabels()) {
        EXPECT_TRUE(colours.empty());
    } else {
        ASSERT_EQ(colours.size(), m.triangles.size());
        for (std::size_t f = 0; f < colours.size(); ++f) {
            const std::uint32_t c = labelColour(legend, m.faceLabels[f]);
            ASSERT_EQ(colours[f], (Rgb{std::uint8_t(c >> 16), std::uint8_t(c >> 8), std::uint8_t(c)})) << "face " << f;
        }
    }
    // Comments: the metadata in order, and a legend entry for every value used.
    const std::vector<std::string> comments = io::readPlyComments(path);
    EXPECT_EQ(metadataFromPlyComments(comments), meta);
    const Legend read = legendFromPlyComments(comments);
    for (std::int32_t v : std::set<std::int32_t>(m.faceLabels.begin(), m.faceLabels.end())) {
        const LabelDef* d = findLabel(read, v);
        ASSERT_NE(d, nullptr) << "label " << v;
        const LabelDef want = describedLabel(legend, v);
        EXPECT_EQ(d->cls, want.cls);
        EXPECT_EQ(d->scarNumber, want.scarNumber);
        EXPECT_EQ(d->removalOrder, want.removalOrder);
        EXPECT_EQ(d->colour, labelColour(legend, v));
        EXPECT_EQ(d->name, want.name);
    }
    // assimp: counts and positions, face by face.
    Imported in;
    ASSERT_NE(importWithAssimp(path, in), nullptr) << path << ": " << in.importer.GetErrorString();
    expectFacesInOrder(in.scene, m, true);
}

void checkObj(const std::filesystem::path& path, const IndexedMesh& m, const Legend& legend, const MetadataFields& meta) {
    std::filesystem::path mtl = path;
    mtl.replace_extension(".mtl");
    ASSERT_TRUE(std::filesystem::exists(mtl));
    const std::vector<std::string> obj = lines(readText(path));
    // Vertices are listed once each, faces once each.
    EXPECT_EQ(std::count_if(obj.begin(), obj.end(), [](const std::string& l) { return l.starts_with("v "); }),
              static_cast<std::ptrdiff_t>(m.vertices.size()));
    EXPECT_EQ(std::count_if(obj.begin(), obj.end(), [](const std::string& l) { return l.starts_with("f "); }),
              static_cast<std::ptrdiff_t>(m.triangles.size()));
    EXPECT_NE(std::find(obj.begin(), obj.end(), "mtllib " + mtl.filename().string()), obj.end());
    for (const auto& [key, value] : meta) {
        EXPECT_NE(std::find(obj.begin(), obj.end(), "# " + key + ": " + escapeValue(value)), obj.end()) << key;
    }
    Imported in;
    ASSERT_NE(importWithAssimp(path, in), nullptr) << path << ": " << in.importer.GetErrorString();
    expectFacesByMaterial(in.scene, m, legend, false, [](std::uint32_t c) { return c / 255.0; });
    // assimp gives every corner its own vertex; together they are the mesh's positions.
    std::set<std::array<float, 3>> positions;
    for (unsigned i = 0; i < in.scene->mNumMeshes; ++i) {
        const aiMesh* got = in.scene->mMeshes[i];
        EXPECT_EQ(got->mNumVertices, 3 * got->mNumFaces);
        for (unsigned k = 0; k < got->mNumVertices; ++k) positions.insert({got->mVertices[k].x, got->mVertices[k].y, got->mVertices[k].z});
    }
    EXPECT_EQ(positions.size(), distinctPositions(m));
}

void checkStl(const std::filesystem::path& path, const IndexedMesh& m, const MetadataFields& meta) {
    const std::string bytes = readText(path);
    ASSERT_EQ(bytes.size(), 84 + 50 * m.triangles.size());
    const std::string header = bytes.substr(0, 80);
    const auto inventory = std::find_if(meta.begin(), meta.end(), [](const auto& f) { return f.first == "inventory"; });
    if (inventory != meta.end()) {
        EXPECT_EQ(header.substr(0, header.find('\0')), "Lithoscan " + inventory->second);
    }
    Imported in;
    ASSERT_NE(importWithAssimp(path, in), nullptr) << path << ": " << in.importer.GetErrorString();
    expectFacesInOrder(in.scene, m, true);
    EXPECT_EQ(in.scene->mMeshes[0]->mNumVertices, 3 * m.triangles.size());
}

void checkOff(const std::filesystem::path& path, const IndexedMesh& m, const Legend& legend, const MetadataFields& meta) {
    const std::vector<std::string> text = lines(readText(path));
    ASSERT_GT(text.size(), 2u);
    EXPECT_EQ(text[0], m.vertices.hasNormals() ? "NOFF" : "OFF");
    std::size_t at = 1;
    std::vector<std::string> comments;
    while (at < text.size() && text[at].starts_with("# ")) comments.push_back(text[at++].substr(2));
    EXPECT_EQ(metadataFromPlyComments(comments), meta);
    // Face lines: "3 a b c r g b" with the label's colour as integers; none without labels.
    const std::size_t firstFace = at + 1 + m.vertices.size();
    ASSERT_EQ(text.size(), firstFace + m.triangles.size());
    for (std::size_t f = 0; f < m.triangles.size(); ++f) {
        std::istringstream line(text[firstFace + f]);
        long long n, a, b, c;
        line >> n >> a >> b >> c;
        ASSERT_EQ(n, 3);
        EXPECT_EQ(a, m.triangles[f][0]);
        std::vector<int> rgb;
        for (int x; line >> x;) rgb.push_back(x);
        if (!m.hasFaceLabels()) {
            EXPECT_TRUE(rgb.empty());
            continue;
        }
        const std::uint32_t col = labelColour(legend, m.faceLabels[f]);
        ASSERT_EQ(rgb, (std::vector<int>{int(col >> 16), int((col >> 8) & 0xff), int(col & 0xff)})) << "face " << f;
    }
    // core/io reads it too (comments and colours skipped).
    const IndexedMesh back = readMesh(path);
    EXPECT_EQ(back.triangles, m.triangles);
    Imported in;
    ASSERT_NE(importWithAssimp(path, in), nullptr) << path << ": " << in.importer.GetErrorString();
    expectFacesInOrder(in.scene, m, false);
    EXPECT_EQ(in.scene->mMeshes[0]->mNumVertices, m.vertices.size());
}

// The world transform of the node that holds the meshes.
aiMatrix4x4 meshNodeTransform(const aiNode* node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 world = parent * node->mTransformation;
    if (node->mNumMeshes > 0) return world;
    for (unsigned i = 0; i < node->mNumChildren; ++i) {
        const aiMatrix4x4 t = meshNodeTransform(node->mChildren[i], world);
        if (!t.IsIdentity()) return t;
    }
    return aiMatrix4x4();
}

void checkGlb(const std::filesystem::path& path, const IndexedMesh& m, const Legend& legend, const MetadataFields& meta) {
    Imported in;
    ASSERT_NE(importWithAssimp(path, in), nullptr) << path << ": " << in.importer.GetErrorString();
    // Positions are the mesh's floats exactly; each primitive shares the whole vertex array.
    expectFacesByMaterial(in.scene, m, legend, true, srgbToLinear);
    for (unsigned i = 0; i < in.scene->mNumMeshes; ++i) EXPECT_EQ(in.scene->mMeshes[i]->mNumVertices, m.vertices.size());
    // The node takes millimetres to metres: a vertex lands at a thousandth of its coordinates.
    const aiMatrix4x4 world = meshNodeTransform(in.scene->mRootNode, aiMatrix4x4());
    const Eigen::Vector3f p = m.vertices.position(m.triangles[0][1]);
    const aiVector3D q = world * aiVector3D(p.x(), p.y(), p.z());
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(q[c], 0.001 * p[c], 1e-9 + 1e-6 * std::abs(0.001 * p[c]));

    // The JSON, against the specification's rules that assimp does not check.
    std::size_t binLength = 0;
    const std::string glb = readText(path);
    ASSERT_GT(glb.size(), 28u);
    const nlohmann::json j = glbJson(glb, &binLength);
    EXPECT_EQ(j["asset"]["version"], "2.0");
    ASSERT_EQ(j["buffers"].size(), 1u);
    const std::size_t bufferLength = j["buffers"][0]["byteLength"];
    EXPECT_LE(bufferLength, binLength);
    EXPECT_GT(bufferLength + 4, binLength);
    for (const auto& view : j["bufferViews"]) {
        const std::size_t offset = view.value("byteOffset", 0), length = view["byteLength"];
        EXPECT_EQ(offset % 4, 0u);
        EXPECT_LE(offset + length, bufferLength);
    }
    for (const auto& a : j["accessors"]) EXPECT_EQ(a.value("byteOffset", 0) % 4, 0u);
    const auto& prims = j["meshes"][0]["primitives"];
    const auto& position = j["accessors"][prims[0]["attributes"]["POSITION"].get<int>()];
    ASSERT_TRUE(position.contains("min") && position.contains("max"));
    for (int c = 0; c < 3; ++c) {
        float lo = INFINITY, hi = -INFINITY;
        for (std::size_t i = 0; i < m.vertices.size(); ++i) {
            lo = std::min(lo, m.vertices.position(i)[c]);
            hi = std::max(hi, m.vertices.position(i)[c]);
        }
        EXPECT_EQ(position["min"][c].get<double>(), lo);
        EXPECT_EQ(position["max"][c].get<double>(), hi);
    }
    EXPECT_EQ(j["nodes"][0]["scale"], nlohmann::json({0.001, 0.001, 0.001}));
    for (const auto& prim : prims) {
        EXPECT_EQ(prim["mode"], 4);
        EXPECT_EQ(j["accessors"][prim["indices"].get<int>()]["componentType"], 5125);
        const std::int32_t value = prim["extras"]["label"];
        const LabelDef want = describedLabel(legend, value);
        EXPECT_EQ(prim["extras"]["class"], std::string(labelClassKey(want.cls)));
        EXPECT_EQ(prim["extras"]["name"], want.name);
        EXPECT_EQ(j["materials"][prim["material"].get<int>()]["name"], "label_" + std::to_string(value));
    }
    for (const auto& [key, value] : meta) {
        EXPECT_EQ(j["scenes"][0]["extras"][key], value) << key;
        EXPECT_EQ(j["asset"]["extras"]["metadata"][key], value) << key;
    }
}

const char* const kExtensions[] = {".ply", ".obj", ".stl", ".off", ".glb"};

// Exports `m` to every format under `dir` and reads each file back.
void exportAndCheckAll(const std::filesystem::path& dir, const IndexedMesh& m, const Legend& legend,
                       const MetadataFields& meta) {
    for (const char* ext : kExtensions) {
        SCOPED_TRACE(ext);
        const std::filesystem::path path = dir / (std::string("artifact") + ext);
        exportLabelledMesh(path, m, legend, meta);
        const std::string e = ext;
        if (e == ".ply") checkPly(path, m, legend, meta);
        if (e == ".obj") checkObj(path, m, legend, meta);
        if (e == ".stl") checkStl(path, m, meta);
        if (e == ".off") checkOff(path, m, legend, meta);
        if (e == ".glb") checkGlb(path, m, legend, meta);
    }
}

std::vector<std::string> folderContents(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
    return names;
}

}  // namespace

TEST(MeshExport, FormatFollowsTheExtensionInAnyCase) {
    EXPECT_EQ(exportFormatFromPath("a/b.ply"), ExportFormat::Ply);
    EXPECT_EQ(exportFormatFromPath("b.OBJ"), ExportFormat::Obj);
    EXPECT_EQ(exportFormatFromPath("b.Stl"), ExportFormat::Stl);
    EXPECT_EQ(exportFormatFromPath("b.off"), ExportFormat::Off);
    EXPECT_EQ(exportFormatFromPath("b.GLB"), ExportFormat::Glb);
    EXPECT_EQ(exportFormatFromPath("b.gltf"), std::nullopt);
    EXPECT_EQ(exportFormatFromPath("ply"), std::nullopt);
}

TEST(MeshExport, SyntheticStoneToolKeepsItsScarsInEveryFormat) {
    const IndexedMesh tool = stoneTool();
    const std::set<std::int32_t> scars(tool.faceLabels.begin(), tool.faceLabels.end());
    ASSERT_GE(scars.size(), 4u);  // cortex and several scars: the grouping has work to do
    ASSERT_EQ(tool.faceLabels.size(), tool.triangles.size());
    test::ScratchDir dir;
    exportAndCheckAll(dir.path(), tool, defaultLegend(tool.faceLabels), testMetadata());
}

TEST(MeshExport, ExtremeLabelsOnSeparateFacesSurviveEveryFormat) {
    test::ScratchDir dir;
    for (bool normals : {false, true}) {
        SCOPED_TRACE(normals ? "with normals" : "without normals");
        exportAndCheckAll(dir.path(), scatteredFaces(normals), testLegend(), testMetadata());
    }
}

TEST(MeshExport, UnlabelledMeshIsWrittenWithoutLabels) {
    test::ScratchDir dir;
    exportAndCheckAll(dir.path(), unlabelledGrid(), {}, {});
    // The PLY has no label property at all, so a reader sees "no labels", not "all zero".
    EXPECT_EQ(readText(dir / "artifact.ply").find("property int label"), std::string::npos);
}

TEST(MeshExport, PlyHeaderHoldsTheMetadataAndTheLegendAsComments) {
    test::ScratchDir dir;
    const IndexedMesh m = scatteredFaces(false);
    exportLabelledMesh(dir / "a.ply", m, testLegend(), testMetadata());
    const std::vector<std::string> c = io::readPlyComments(dir / "a.ply");
    const std::vector<std::string> want = {
        "lithoscan inventory: 2026-LS-0001", "lithoscan site: Grotte du Renne, layer X",
        "lithoscan note: two lines:\\nfirst \\\\ second", "lithoscan label: a key that looks like a legend line",
        "lithoscan label 13 ridge scar=0 order=0 colour=#123456 name=ridge between 1 and 2:\\nsharp \\\\ clear",
        "lithoscan label 2147483647 retouch scar=0 order=0 colour=#fe0102 name=retouch",
        "lithoscan label 77 break scar=0 order=0 colour=#9467bd name=",
        "lithoscan label -2147483648 filled scar=0 order=0 colour=#e377c2 name="};
    for (const std::string& w : want) EXPECT_NE(std::find(c.begin(), c.end(), w), c.end()) << w;
    const std::string header = readText(dir / "a.ply").substr(0, 4096);
    EXPECT_NE(header.find("property int label\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header"),
              std::string::npos);
    EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
    // The legend read back is the legend written, extras for the values it lacked included.
    const Legend back = legendFromPlyComments(c);
    const LabelDef* ridge = findLabel(back, 13);
    ASSERT_NE(ridge, nullptr);
    EXPECT_EQ(ridge->name, "ridge between 1 and 2:\nsharp \\ clear");
    EXPECT_EQ(ridge->cls, LabelClass::Ridge);
    const LabelDef* scar2 = findLabel(back, 2);
    ASSERT_NE(scar2, nullptr);
    EXPECT_EQ(scar2->removalOrder, 1);
    EXPECT_EQ(scar2->scarNumber, 2);
    EXPECT_EQ(scar2->colour, 0x00ff80u);
}

TEST(MeshExport, EscapedValuesComeBackUnchanged) {
    for (const std::string v : {"", "plain", "a\nb", "\\", "\n\r\\n", "trailing \\", "x\\ny"}) {
        const std::string e = escapeValue(v);
        EXPECT_EQ(e.find_first_of("\r\n"), std::string::npos) << v;
        EXPECT_EQ(unescapeValue(e), v);
    }
}

TEST(MeshExport, StlHeaderNamesTheInventory) {
    test::ScratchDir dir;
    exportLabelledMesh(dir / "a.stl", unlabelledGrid(), {}, {{"inventory", "2026-LS-0042"}});
    EXPECT_EQ(readText(dir / "a.stl").substr(0, 23), std::string("Lithoscan 2026-LS-0042") + '\0');
    exportLabelledMesh(dir / "b.stl", unlabelledGrid(), {}, {});
    EXPECT_FALSE(readText(dir / "b.stl").starts_with("solid"));
}

TEST(MeshExport, FailedWriteThrowsIoErrorAndLeavesNoFile) {
    test::ScratchDir dir;
    const IndexedMesh m = scatteredFaces(true);
    for (const char* ext : kExtensions) {
        const std::filesystem::path target = dir / "missing" / (std::string("a") + ext);
        try {
            exportLabelledMesh(target, m, testLegend(), testMetadata());
            ADD_FAILURE() << ext << ": no exception";
        } catch (const IoError& e) {
            EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
        }
        EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
    }
    EXPECT_TRUE(folderContents(dir.path()).empty());
}

TEST(MeshExport, UnknownExtensionThrowsIoErrorNamingTheFile) {
    test::ScratchDir dir;
    try {
        exportLabelledMesh(dir / "a.gltf", unlabelledGrid(), {}, {});
        ADD_FAILURE() << "no exception";
    } catch (const IoError& e) {
        EXPECT_EQ(e.file(), dir / "a.gltf");
    }
    EXPECT_TRUE(folderContents(dir.path()).empty());
}

TEST(MeshExport, InconsistentDataIsRefusedBeforeAnyFileIsWritten) {
    test::ScratchDir dir;
    IndexedMesh fewLabels = scatteredFaces(false);
    fewLabels.faceLabels.pop_back();
    IndexedMesh badIndex = scatteredFaces(false);
    badIndex.triangles[5][2] = static_cast<std::uint32_t>(badIndex.vertices.size());
    for (const char* ext : kExtensions) {
        const std::filesystem::path p = dir / (std::string("a") + ext);
        EXPECT_THROW(exportLabelledMesh(p, fewLabels, {}, {}), InvalidArgument) << ext;
        EXPECT_THROW(exportLabelledMesh(p, badIndex, {}, {}), InvalidArgument) << ext;
        EXPECT_THROW(exportLabelledMesh(p, unlabelledGrid(), {}, {{"two words", "x"}}), InvalidArgument) << ext;
        EXPECT_THROW(exportLabelledMesh(p, unlabelledGrid(), {}, {{"a:b", "x"}}), InvalidArgument) << ext;
        EXPECT_THROW(exportLabelledMesh(p, unlabelledGrid(), {}, {{"", "x"}}), InvalidArgument) << ext;
    }
    IndexedMesh notFinite = unlabelledGrid();
    notFinite.vertices.xs()[3] = NAN;
    EXPECT_THROW(exportLabelledMesh(dir / "n.glb", notFinite, {}, {}), InvalidArgument);
    EXPECT_TRUE(folderContents(dir.path()).empty());
}

TEST(MeshExport, FormatsWithoutVerticesOfTheirOwnRefuseAMeshWithoutTriangles) {
    test::ScratchDir dir;
    IndexedMesh points = unlabelledGrid();
    points.triangles.clear();
    EXPECT_THROW(exportLabelledMesh(dir / "a.stl", points, {}, {}), IoError);
    EXPECT_THROW(exportLabelledMesh(dir / "a.glb", points, {}, {}), IoError);
    EXPECT_TRUE(folderContents(dir.path()).empty());
    exportLabelledMesh(dir / "a.ply", points, {}, {});
    EXPECT_EQ(readMesh(dir / "a.ply").vertices.size(), points.vertices.size());
}
