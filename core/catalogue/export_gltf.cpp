// glTF 2.0 binary (.glb) through tinygltf (Khronos, "glTF 2.0 Specification", 2021; section
// numbers below are of that text). The file holds one scene with one node and one mesh:
//   - the node scales by 0.001: glTF's unit of length is the metre (3.4 "Coordinate System
//     and Units"), Lithoscan's meshes are in millimetres, and a node transform keeps the
//     stored positions exactly the mesh's floats;
//   - one primitive per label value (3.7.2 "Meshes": each primitive has its own material),
//     all sharing the POSITION accessor (float32 VEC3 with the min and max that 3.7.2.1
//     requires) and, when the mesh has unit normals everywhere, the NORMAL accessor; each
//     primitive's indices are uint32 (an index never reaches 2^32 - 1, which 3.7.2.1 forbids);
//   - one material per label value, `label_<value>`, its pbrMetallicRoughness baseColorFactor
//     the label's colour converted from sRGB to linear (3.9.2: the factor is linear; viewers
//     convert back on display, so the legend's hex colour shows), metallic 0 (stone is a
//     dielectric), roughness 1, double-sided (a scan may be open); the sRGB hex in its extras;
//   - the label's value, class, scar number, order of removal, name and hex colour in the
//     primitive's `extras`, the metadata as an object in `asset.extras.metadata` and in the
//     scene's `extras` (which Blender imports as custom properties).
// The binary buffer is positions, normals, then the indices grouped by label: every part is a
// multiple of 4 bytes long, so every buffer view and accessor offset is 4-byte aligned (3.6.2.4
// "Data Alignment"); tinygltf pads the JSON chunk with spaces and the BIN chunk with zeros
// (4.4.3 "Chunks"). The bytes are assembled in memory and written atomically.
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include <tiny_gltf.h>

#include "base/error.h"
#include "catalogue/export_formats.h"
#include "io/atomic_file.h"

namespace lithoscan::cat::detail {
namespace {

constexpr double kMillimetre = 0.001;  // metres
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

double srgbToLinear(std::uint8_t c) noexcept {
    const double s = c / 255.0;
    return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

template <class T>
void append(std::vector<unsigned char>& bytes, const T& value) {
    const std::size_t at = bytes.size();
    bytes.resize(at + sizeof(T));
    std::memcpy(bytes.data() + at, &value, sizeof(T));
}

// A buffer view over [offset, end of bytes) of buffer 0.
int addBufferView(tinygltf::Model& model, std::size_t offset, std::size_t end, int target) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = end - offset;
    view.target = target;
    model.bufferViews.push_back(view);
    return static_cast<int>(model.bufferViews.size()) - 1;
}

int addVec3Accessor(tinygltf::Model& model, int view, std::size_t count) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = TINYGLTF_TYPE_VEC3;
    a.count = count;
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size()) - 1;
}

void checkPositions(const ExportJob& job) {
    const PointCloud& v = job.mesh.vertices;
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (!std::isfinite(v.xs()[i]) || !std::isfinite(v.ys()[i]) || !std::isfinite(v.zs()[i])) {
            throw InvalidArgument("cannot export to glTF: vertex " + std::to_string(i) + " is not a finite point");
        }
    }
    if (v.size() >= std::numeric_limits<std::uint32_t>::max()) {
        throw InvalidArgument("cannot export to glTF: more vertices than uint32 indices can name");
    }
}

// Unit normals for glTF's NORMAL (3.7.2.1 requires unit length), or none when a vertex has a
// zero or non-finite normal.
std::vector<float> unitNormals(const PointCloud& v) {
    if (!v.hasNormals()) return {};
    std::vector<float> out(3 * v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        const double x = v.nxs()[i], y = v.nys()[i], z = v.nzs()[i];
        const double len = std::sqrt(x * x + y * y + z * z);
        if (!(len > 0.0) || !std::isfinite(len)) return {};
        out[3 * i] = static_cast<float>(x / len);
        out[3 * i + 1] = static_cast<float>(y / len);
        out[3 * i + 2] = static_cast<float>(z / len);
    }
    return out;
}

// Positions into the buffer and their accessor, with the min and max 3.7.2.1 requires.
int addPositions(tinygltf::Model& model, std::vector<unsigned char>& bytes, const PointCloud& v) {
    const std::size_t start = bytes.size();
    std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < v.size(); ++i) {
        const float p[3] = {v.xs()[i], v.ys()[i], v.zs()[i]};
        for (int k = 0; k < 3; ++k) {
            append(bytes, p[k]);
            lo[k] = std::min(lo[k], static_cast<double>(p[k]));
            hi[k] = std::max(hi[k], static_cast<double>(p[k]));
        }
    }
    const int accessor = addVec3Accessor(model, addBufferView(model, start, bytes.size(), kArrayBuffer), v.size());
    model.accessors[accessor].minValues = lo;
    model.accessors[accessor].maxValues = hi;
    return accessor;
}

int addNormals(tinygltf::Model& model, std::vector<unsigned char>& bytes, const std::vector<float>& normals) {
    const std::size_t start = bytes.size();
    for (float n : normals) append(bytes, n);
    return addVec3Accessor(model, addBufferView(model, start, bytes.size(), kArrayBuffer), normals.size() / 3);
}

tinygltf::Value labelExtras(const LabelDef& d) {
    tinygltf::Value::Object o;
    o["label"] = tinygltf::Value(static_cast<int>(d.value));
    o["class"] = tinygltf::Value(std::string(labelClassKey(d.cls)));
    o["scar"] = tinygltf::Value(d.scarNumber);
    o["order"] = tinygltf::Value(d.removalOrder);
    o["name"] = tinygltf::Value(d.name);
    o["colour"] = tinygltf::Value(colourHex(d.colour));
    return tinygltf::Value(std::move(o));
}

tinygltf::Value metadataExtras(const MetadataFields& metadata) {
    tinygltf::Value::Object o;
    for (const auto& [key, value] : metadata) o.emplace(key, tinygltf::Value(value));  // the first of a repeated key
    return tinygltf::Value(std::move(o));
}

int addMaterial(tinygltf::Model& model, std::int32_t value, std::uint32_t colour) {
    tinygltf::Material m;
    m.name = "label_" + std::to_string(value);
    const auto rgb = colourBytes(colour);
    m.pbrMetallicRoughness.baseColorFactor = {srgbToLinear(rgb[0]), srgbToLinear(rgb[1]), srgbToLinear(rgb[2]), 1.0};
    m.pbrMetallicRoughness.metallicFactor = 0.0;
    m.pbrMetallicRoughness.roughnessFactor = 1.0;
    m.doubleSided = true;
    tinygltf::Value::Object extras;
    extras["colour"] = tinygltf::Value(colourHex(colour));
    m.extras = tinygltf::Value(std::move(extras));
    model.materials.push_back(m);
    return static_cast<int>(model.materials.size()) - 1;
}

// The indices of every label group, one after another in one buffer view, and a primitive
// (with its material and extras) per group.
void addPrimitives(tinygltf::Model& model, std::vector<unsigned char>& bytes, const ExportJob& job,
                   tinygltf::Mesh& mesh, int positions, int normals) {
    const LabelGroups groups = groupFacesByLabel(job.mesh);
    const std::size_t start = bytes.size();
    for (std::uint32_t f : groups.faces)
        for (std::uint32_t i : job.mesh.triangles[f]) append(bytes, i);
    const int view = addBufferView(model, start, bytes.size(), kElementArrayBuffer);
    for (std::size_t g = 0; g < groups.values.size(); ++g) {
        const std::int32_t value = groups.values[g];
        tinygltf::Accessor indices;
        indices.bufferView = view;
        indices.byteOffset = 12 * groups.firstFace[g];
        indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        indices.type = TINYGLTF_TYPE_SCALAR;
        indices.count = 3 * (groups.firstFace[g + 1] - groups.firstFace[g]);
        model.accessors.push_back(indices);

        tinygltf::Primitive p;
        p.attributes["POSITION"] = positions;
        if (normals >= 0) p.attributes["NORMAL"] = normals;
        p.indices = static_cast<int>(model.accessors.size()) - 1;
        p.material = addMaterial(model, value, labelColour(job.legend, value));
        p.mode = TINYGLTF_MODE_TRIANGLES;
        p.extras = labelExtras(describedLabel(job.legend, value));
        mesh.primitives.push_back(std::move(p));
    }
}

tinygltf::Model buildModel(const ExportJob& job) {
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "Lithoscan";
    tinygltf::Value::Object assetExtras;
    // tinygltf writes an empty object as null; the specification wants extras to be an object.
    if (!job.metadata.empty()) assetExtras["metadata"] = metadataExtras(job.metadata);
    assetExtras["units"] = tinygltf::Value(std::string("positions in millimetres, scaled to metres by the node"));
    model.asset.extras = tinygltf::Value(std::move(assetExtras));

    std::vector<unsigned char> bytes;
    const int positions = addPositions(model, bytes, job.mesh.vertices);
    const std::vector<float> normals = unitNormals(job.mesh.vertices);
    const int normalAccessor = normals.empty() ? -1 : addNormals(model, bytes, normals);
    tinygltf::Mesh mesh;
    const std::string* inventory = findField(job.metadata, "inventory");
    mesh.name = inventory ? *inventory : job.path.stem().string();
    addPrimitives(model, bytes, job, mesh, positions, normalAccessor);
    model.meshes.push_back(std::move(mesh));

    tinygltf::Buffer buffer;
    buffer.data = std::move(bytes);
    model.buffers.push_back(std::move(buffer));

    tinygltf::Node node;
    node.mesh = 0;
    node.name = model.meshes[0].name;
    node.scale = {kMillimetre, kMillimetre, kMillimetre};  // mm -> m (glTF 2.0, 3.4)
    model.nodes.push_back(std::move(node));
    tinygltf::Scene scene;
    scene.nodes = {0};
    if (!job.metadata.empty()) scene.extras = metadataExtras(job.metadata);
    model.scenes.push_back(std::move(scene));
    model.defaultScene = 0;
    return model;
}

}  // namespace

void writeGlbExport(const ExportJob& job) {
    if (job.mesh.triangles.empty()) throw IoError(job.path, "a glTF export needs at least one triangle, and the mesh has none");
    checkPositions(job);
    const tinygltf::Model model = buildModel(job);
    std::ostringstream glb;
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model, glb, false, true) || !glb) {
        throw IoError(job.path, "tinygltf could not serialise the glTF model");
    }
    const std::string bytes = std::move(glb).str();
    io::AtomicFileWriter file(job.path);
    file.write(bytes);
    file.commit();
}

}  // namespace lithoscan::cat::detail
