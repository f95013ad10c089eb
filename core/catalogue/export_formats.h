// The per-format writers behind exportLabelledMesh (mesh_export.h), internal to the catalogue's
// export target, and the small pieces they share: the faces grouped by label, colours, and the
// metadata key check. Every writer gets data that exportLabelledMesh has already checked.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "catalogue/mesh_export.h"

namespace lithoscan::cat::detail {

struct ExportJob {
    const std::filesystem::path& path;
    const IndexedMesh& mesh;
    const Legend& legend;
    const MetadataFields& metadata;
};

// The label of face f: mesh.faceLabels[f], or 0 when the mesh has no labels.
std::int32_t faceLabel(const IndexedMesh& mesh, std::size_t f) noexcept;

// The faces grouped by label value: values ascending, and within a value the faces in the
// mesh's order (the order the OBJ `usemtl` groups and the glTF primitives take).
struct LabelGroups {
    std::vector<std::int32_t> values;      // distinct label values, ascending
    std::vector<std::size_t> firstFace;    // values.size() + 1 offsets into faces
    std::vector<std::uint32_t> faces;      // face indices, grouped
};
LabelGroups groupFacesByLabel(const IndexedMesh& mesh);

// 0xRRGGBB as bytes, and as "#rrggbb".
std::array<std::uint8_t, 3> colourBytes(std::uint32_t rgb) noexcept;
std::string colourHex(std::uint32_t rgb);
// The legend entries a file describes: every entry of the legend, then an implied entry
// (describedLabel) for each value the mesh uses that the legend lacks.
Legend exportedLegend(const Legend& legend, const LabelGroups& groups);
// The value of the first field named `key`, or nullptr.
const std::string* findField(const MetadataFields& metadata, std::string_view key) noexcept;

void writePlyExport(const ExportJob& job);
void writeObjExport(const ExportJob& job);
void writeOffExport(const ExportJob& job);
void writeStlExport(const ExportJob& job);
void writeGlbExport(const ExportJob& job);

}  // namespace lithoscan::cat::detail
