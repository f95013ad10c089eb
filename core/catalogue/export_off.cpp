// OFF with per-face colours (Geomview's Object File Format, "OFF Files" in the Geomview manual,
// section 4.2.1): "OFF" (or "NOFF" with vertex normals), the counts, one vertex per line, and
// one face per line as "3 a b c r g b", the colour of the face's label as three integers
// 0-255, which the manual defines ("3 or 4 integers: RGB[A] values 0..255") and MeshLab
// (vcglib's import_off.h) reads as bytes when the numbers have no decimal point. An
// unlabelled mesh gets no face colours.
//
// The metadata and the legend go in '#' comment lines between the keyword line and the
// counts: the manual allows comments anywhere; assimp's OFF importer (code/AssetLib/OFF/
// OFFLoader.cpp) skips comment lines only up to the counts (it reads vertex and face lines
// without skipping any), vcglib skips them on any line, and core/io's reader anywhere. So
// after the first line, before the counts, is the one place every reader accepts.
#include "catalogue/export_formats.h"
#include "io/atomic_file.h"
#include "io/text_output.h"

namespace lithoscan::cat::detail {

void writeOffExport(const ExportJob& job) {
    const IndexedMesh& mesh = job.mesh;
    const PointCloud& v = mesh.vertices;
    const bool normals = v.hasNormals();
    io::AtomicFileWriter file(job.path);
    io::TextOut out(file, 9);  // 9 digits give every float back exactly
    out.put(normals ? "NOFF\n" : "OFF\n");
    for (const auto& [key, value] : job.metadata) out.put("# ").put(plyMetadataComment(key, value)).put('\n');
    if (mesh.hasFaceLabels()) {
        for (const LabelDef& d : exportedLegend(job.legend, groupFacesByLabel(mesh))) out.put("# ").put(plyLegendComment(d)).put('\n');
    }
    out.integer(static_cast<std::int64_t>(v.size())).put(' ').integer(static_cast<std::int64_t>(mesh.triangles.size())).put(" 0\n");
    for (std::size_t i = 0; i < v.size(); ++i) {
        out.number(v.xs()[i]).put(' ').number(v.ys()[i]).put(' ').number(v.zs()[i]);
        if (normals) out.put(' ').number(v.nxs()[i]).put(' ').number(v.nys()[i]).put(' ').number(v.nzs()[i]);
        out.put('\n');
    }
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        const Triangle& t = mesh.triangles[f];
        out.put("3 ").integer(t[0]).put(' ').integer(t[1]).put(' ').integer(t[2]);
        if (mesh.hasFaceLabels()) {
            const auto rgb = colourBytes(labelColour(job.legend, mesh.faceLabels[f]));
            out.put(' ').integer(rgb[0]).put(' ').integer(rgb[1]).put(' ').integer(rgb[2]);
        }
        out.put('\n');
    }
    file.commit();
}

}  // namespace lithoscan::cat::detail
