// Getting artifacts into and out of the catalogue (issue 14, "Import and export"): meshes and
// point clouds made elsewhere with their metadata from a lab's CSV register; an artifact's mesh
// with its labels in any export format (mesh_export.h); metadata and per-scar figures as CSV
// and JSON; a whole collection or a selection as a folder with an index. Also the step that
// stores one artifact of the board pipeline.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "catalogue/catalogue.h"
#include "catalogue/csv.h"
#include "catalogue/mesh_export.h"

namespace lithoscan::cat {

// ---- metadata from a CSV register --------------------------------------------------------

// How a register's columns map to fields: the header names, compared without case, blanks
// and punctuation, with common aliases ("Inv. No." -> inventory, "Type" -> class, "Layer" ->
// context, "Date found" -> find_date, "Location" -> storage), then `explicitMap`
// ("COLUMN=FIELD" pairs). Unknown columns become free fields under their header text.
// A "file" column names the mesh file of each row.
struct ColumnMapping {
    std::vector<std::string> fieldOfColumn;  // per column: a field name, or "file"
};
ColumnMapping mapColumns(const std::vector<std::string>& header, const std::vector<std::pair<std::string, std::string>>& explicitMap = {});
ArtifactMetadata metadataFromRow(const ColumnMapping& mapping, const std::vector<std::string>& row);

struct CsvImportReport {
    std::size_t added = 0, updated = 0, unchanged = 0;
};
// Adds the register's artifacts, or updates the fields of those that exist (non-empty cells
// only), all in one transaction. InvalidArgument naming the line for a row without an inventory
// number or a number that appears twice.
CsvImportReport importMetadataCsv(Catalogue& catalogue, const std::filesystem::path& csv,
                                  const std::vector<std::pair<std::string, std::string>>& explicitMap = {});

// ---- meshes and clouds from other programs -----------------------------------------------

struct ImportOptions {
    std::string inventory;                  // "" -> the PLY's metadata, the CSV's row for the file, or the file name
    std::string collection;
    std::optional<std::filesystem::path> metadataCsv;  // a register with this file's row
    std::vector<std::pair<std::string, std::string>> columnMap;
    std::string annotationSet = "scars";    // a PLY's per-face labels come in as this set
};

struct ImportReport {
    std::int64_t artifactId = 0;
    std::string inventory;
    bool createdArtifact = false;
    MeshInfo mesh;
    bool reconstructed = false;             // the file held points only
    std::size_t facesRefused = 0;           // degenerate faces a half-edge mesh cannot hold
    std::optional<AnnotationVersionInfo> annotations;
};

// A mesh file (PLY, OFF, OBJ, STL, OM) is stored as a new mesh version; its face labels (PLY's
// `int label`, OM's label property) come in as an annotation set with the legend the PLY's
// comments give (or the default one). A point cloud (PLY without faces, XYZ, PCD, ...) is
// reconstructed first (core/reconstruction, hole filling) and stored with its cloud. All of it
// is one transaction.
ImportReport importFile(Catalogue& catalogue, const std::filesystem::path& file, const ImportOptions& options = {});

// ---- export ------------------------------------------------------------------------------

// The metadata of an artifact in export order (inventory, collection, site, ..., free fields).
MetadataFields exportMetadata(const ArtifactRow& row);

// Per label of an annotation set on its mesh: the class, scar number, removal order, faces
// and area (mm^2).
struct LabelFigures {
    LabelDef label;
    std::size_t faces = 0;
    double area = 0;
};
std::vector<LabelFigures> labelFigures(const IndexedMesh& mesh, const Legend& legend);

struct ExportOptions {
    std::string annotationSet = "scars";  // the set whose labels go out; the mesh's own labels when it has none
    std::optional<int> annotationVersion;
    std::optional<int> meshVersion;
};

// Exports one artifact by the path's extension: a mesh format of mesh_export.h (with its labels),
// .om (OpenMesh with its properties), .json (metadata, mesh figures, provenance, per-label
// figures) or .csv (the per-label figures). Returns the files written.
std::vector<std::filesystem::path> exportArtifact(Catalogue& catalogue, std::int64_t artifactId, const std::filesystem::path& path,
                                                  const ExportOptions& options = {});

// Exports the artifacts to `folder` (made if missing): per artifact its mesh in `meshFormat`
// (an extension such as ".ply") and its JSON record, named by inventory number, and index.csv
// and index.json listing them. Artifacts without a mesh are listed with their metadata only.
struct FolderExportReport {
    std::size_t artifacts = 0, meshes = 0;
    std::vector<std::filesystem::path> files;
};
FolderExportReport exportArtifacts(Catalogue& catalogue, const std::vector<ArtifactRow>& rows, const std::filesystem::path& folder,
                                   const std::string& meshFormat = ".ply", const ExportOptions& options = {});

// ---- JSON for the CLI and for files ------------------------------------------------------
std::string artifactsJson(const std::vector<ArtifactRow>& rows);
std::string artifactJson(Catalogue& catalogue, const ArtifactRow& row);
std::string infoJson(const CatalogueInfo& info);
std::string historyJson(const std::vector<HistoryEntry>& history);
std::string checkJson(const CheckReport& report);

// A file-system-safe name for an inventory number ("2026/LS 12" -> "2026_LS_12").
std::string safeFileName(const std::string& inventory);

// ---- the board pipeline's results ------------------------------------------------------

// "2026-LS-{n:04}" with n = 7 -> "2026-LS-0007"; {n} alone is plain. InvalidArgument for a
// pattern without {n...}.
std::string formatInventory(const std::string& pattern, int n);

struct ProcessedArtifact {
    ArtifactMetadata meta;          // its inventory number (and collection) at least
    const IndexedMesh* mesh = nullptr;  // in the artifact's frame; labels -1 on filled faces
    const PointCloud* cloud = nullptr;  // the merged cloud
    Provenance provenance;
};
struct StoredArtifact {
    std::int64_t artifactId = 0;
    bool created = false;
    MeshInfo mesh;
};
// One transaction: the artifact (added when its number is new), a new mesh version, the cloud
// and the provenance.
StoredArtifact storeProcessedArtifact(Catalogue& catalogue, const ProcessedArtifact& artifact);

}  // namespace lithoscan::cat
