// OBJ with an MTL library (Wavefront, "Advanced Visualizer" manual, appendices B1 "Object Files
// (.obj)" and B2 "Material Library File (.mtl)"): NAME.obj names NAME.mtl with `mtllib`; the
// MTL defines one material `label_<value>` per label value the mesh uses, with its colour as
// the diffuse `Kd` (and as `Ka`, so that viewers that light with ambient show the same hue),
// and a comment that says what the label is; the OBJ lists every vertex once (`v`, and `vn`
// with the same index when the mesh has normals) and then the faces grouped by label, each
// group after its `usemtl`. The metadata goes in `#` comments at the top of the OBJ.
//
// Both files are written atomically; the MTL is committed first, so an OBJ never names a
// library that is not complete (a failure of the OBJ's own commit leaves the new MTL beside
// the old OBJ).
#include <charconv>

#include "catalogue/export_formats.h"
#include "io/atomic_file.h"
#include "io/text_output.h"

namespace lithoscan::cat::detail {
namespace {

constexpr int kFloatDigits = 9;  // every float comes back exactly (IEEE 754-2008, 5.12.2)

std::string materialName(std::int32_t value) { return "label_" + std::to_string(value); }

// A colour channel as a fraction of one, with enough digits that round(x * 255) gives it back.
void putChannel(io::TextOut& out, std::uint8_t c) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<double>(c) / 255.0, std::chars_format::fixed, 6);
    out.put(std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)));
}

std::string describe(const LabelDef& d) {
    std::string s = "# label " + std::to_string(d.value) + ": " + std::string(labelClassKey(d.cls));
    if (d.cls == LabelClass::FlakeScar) {
        s += ", scar " + std::to_string(d.scarNumber);
        if (d.removalOrder > 0) s += ", order " + std::to_string(d.removalOrder);
    }
    if (!d.name.empty()) s += ", name " + escapeValue(d.name);
    return s + ", colour " + colourHex(d.colour) + "\n";
}

void writeMtl(io::AtomicFileWriter& file, const ExportJob& job, const LabelGroups& groups) {
    io::TextOut out(file, kFloatDigits);
    out.put("# Lithoscan legend: one material per label value of ").put(job.path.filename().string()).put('\n');
    for (std::int32_t value : groups.values) {
        const LabelDef d = describedLabel(job.legend, value);
        const auto rgb = colourBytes(labelColour(job.legend, value));
        out.put('\n').put(describe(d));
        out.put("newmtl ").put(materialName(value)).put('\n');
        for (const char* key : {"Ka ", "Kd "}) {
            out.put(key);
            putChannel(out, rgb[0]);
            out.put(' ');
            putChannel(out, rgb[1]);
            out.put(' ');
            putChannel(out, rgb[2]);
            out.put('\n');
        }
        out.put("Ks 0 0 0\nd 1\nillum 1\n");
    }
}

void writeObj(io::AtomicFileWriter& file, const ExportJob& job, const LabelGroups& groups, const std::string& mtlName) {
    const PointCloud& v = job.mesh.vertices;
    const bool normals = v.hasNormals();
    io::TextOut out(file, kFloatDigits);
    out.put("# Lithoscan labelled mesh\n");
    for (const auto& [key, value] : job.metadata) out.put("# ").put(key).put(": ").put(escapeValue(value)).put('\n');
    out.put("mtllib ").put(mtlName).put('\n');
    for (std::size_t i = 0; i < v.size(); ++i) {
        out.put("v ").number(v.xs()[i]).put(' ').number(v.ys()[i]).put(' ').number(v.zs()[i]).put('\n');
    }
    if (normals) {
        for (std::size_t i = 0; i < v.size(); ++i) {
            out.put("vn ").number(v.nxs()[i]).put(' ').number(v.nys()[i]).put(' ').number(v.nzs()[i]).put('\n');
        }
    }
    out.put("o ").put(job.path.stem().string()).put('\n');
    for (std::size_t g = 0; g < groups.values.size(); ++g) {
        out.put("usemtl ").put(materialName(groups.values[g])).put('\n');
        for (std::size_t k = groups.firstFace[g]; k < groups.firstFace[g + 1]; ++k) {
            out.put('f');
            for (std::uint32_t i : job.mesh.triangles[groups.faces[k]]) {
                const std::int64_t index = std::int64_t{i} + 1;  // OBJ counts from 1
                out.put(' ').integer(index);
                if (normals) out.put("//").integer(index);
            }
            out.put('\n');
        }
    }
}

}  // namespace

void writeObjExport(const ExportJob& job) {
    std::filesystem::path mtlPath = job.path;
    mtlPath.replace_extension(".mtl");
    const LabelGroups groups = groupFacesByLabel(job.mesh);
    io::AtomicFileWriter mtl(mtlPath);
    io::AtomicFileWriter obj(job.path);
    writeMtl(mtl, job, groups);
    writeObj(obj, job, groups, mtlPath.filename().string());
    mtl.commit();
    obj.commit();
}

}  // namespace lithoscan::cat::detail
