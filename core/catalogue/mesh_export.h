// Export of an annotated artifact mesh for other programs (issue 14, "Import and export"): the
// mesh, its per-face labels (flake scars, ridges, cortex, ...), the legend that says what each
// label means, and the catalogue's metadata (inventory number, site, ...). Each format carries
// the labels as far as it can:
//   PLY   binary little endian; per-face `int label` (exact) and `uchar red green blue`; the
//         metadata and the legend as header comments (see plyMetadataComment, plyLegendComment).
//   OBJ   with an MTL beside it: one material `label_<value>` per label value, faces grouped
//         by `usemtl`; metadata as `#` comments.
//   STL   binary, geometry only; the 80-byte header names the inventory number.
//   OFF   per-face colours `3 a b c r g b` (integers 0-255); metadata as `#` comments.
//   GLB   glTF 2.0 binary: one primitive and material per label value, labels in `extras`,
//         metadata in the asset's and the scene's `extras`, scaled from mm to metres.
// Qt-free (plain C++ on core/io and core/mesh), so that the CLI uses it without Qt.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "catalogue/labels.h"
#include "mesh/indexed_mesh.h"

namespace lithoscan::cat {

// Ordered key/value pairs, e.g. {"inventory", "2026-LS-0001"}, {"site", "..."}. A key is
// non-empty and holds no blank, control character or ':'; a value is any text.
using MetadataFields = std::vector<std::pair<std::string, std::string>>;

enum class ExportFormat { Ply, Obj, Stl, Off, Glb };

// The format of a path by its extension (case-insensitive): .ply .obj .stl .off .glb.
std::optional<ExportFormat> exportFormatFromPath(const std::filesystem::path& path);
const char* exportFormatName(ExportFormat format) noexcept;

// Writes `mesh` (with mesh.faceLabels empty, which counts as every face 0, or one per
// triangle) to `path` in the format of its extension; OBJ also writes NAME.mtl beside NAME.obj.
// Each file is written atomically (a temporary file renamed over the target when complete).
// Throws IoError naming the file for an unknown extension or a failed write, InvalidArgument
// for inconsistent data (a label count that differs from the triangle count, an index past
// the vertices, a channel of the wrong length, a malformed metadata key, non-finite positions
// in glTF), and IoError for a mesh without triangles in STL or glTF.
void exportLabelledMesh(const std::filesystem::path& path, const IndexedMesh& mesh, const Legend& legend,
                        const MetadataFields& metadata);

// ---- the text of the metadata and the legend, shared by the formats ------------------------

// A value with '\' written as "\\", a line feed as "\n" and a carriage return as "\r", so that
// it fits on one line; unescapeValue undoes it.
std::string escapeValue(std::string_view text);
std::string unescapeValue(std::string_view text);

// "lithoscan KEY: VALUE" (VALUE escaped): a PLY comment without its keyword.
std::string plyMetadataComment(std::string_view key, std::string_view value);
// "lithoscan label VALUE CLASSKEY scar=N order=M colour=#RRGGBB name=NAME" (NAME escaped).
std::string plyLegendComment(const LabelDef& label);

// The inverse of the two above over a file's comments (io::readPlyComments); other comments
// are skipped. A legend line that does not parse is skipped as well.
MetadataFields metadataFromPlyComments(const std::vector<std::string>& comments);
Legend legendFromPlyComments(const std::vector<std::string>& comments);

// The legend entry that describes `value` in an export: the legend's own, else the one
// defaultLegend gives it (0 not labelled, negative filled, positive flake scar number value).
LabelDef describedLabel(const Legend& legend, std::int32_t value);

}  // namespace lithoscan::cat
