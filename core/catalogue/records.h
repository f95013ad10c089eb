// The records of the artifact catalogue (issue 14), as plain structs without Qt, so that the CLI,
// the GUI and the tests read them alike. Times are ISO 8601 UTC text ("2026-12-21T14:03:07Z").
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "catalogue/labels.h"

namespace lithoscan::cat {

// What a lab records of a find. `inventory` is unique within a collection.
struct ArtifactMetadata {
    std::string inventory, collection, site, context, square, material, typology, description, finder, findDate,
        storage, notes;
    std::map<std::string, std::string> fields;  // free key-value fields of the lab's own
};

// The metadata fields by their names in the catalogue, the CLI (--filter, --set) and CSV files:
// inventory, collection, site, context, square, material, class, description, finder,
// find_date, storage, notes. Any other name is a free field.
const std::vector<std::string>& standardFieldNames();
bool isStandardField(const std::string& name);
// A field's value by name (standard or free; "" when absent) and setting it.
std::string fieldValue(const ArtifactMetadata& m, const std::string& name);
void setFieldValue(ArtifactMetadata& m, const std::string& name, const std::string& value);

struct Bounds {
    std::array<double, 3> min{}, max{};
};

// One stored version of an artifact's mesh.
struct MeshInfo {
    std::int64_t id = 0;
    int version = 0;             // 1, 2, ... per artifact
    bool current = false;        // the version the artifact shows
    std::size_t vertices = 0, faces = 0;
    Bounds bounds;
    double area = 0;             // mm^2
    std::optional<double> volume;  // mm^3, when the mesh is closed
    std::string source;          // "pipeline", "import:FILE", ...
    std::string created, author;
};

struct ArtifactRow {
    std::int64_t id = 0;
    ArtifactMetadata meta;
    std::int64_t rowVersion = 0;  // grows with each metadata edit: stale edits are refused
    std::string created, modified;
    std::optional<MeshInfo> currentMesh;
};

// Where a scan came from and what was done to it (seed paper sections II-III).
struct StageRecord {
    std::string stage;         // "grouping", "merging", "registration", "reconstruction", "hole_filling", "import"
    std::string optionsJson;   // the options the stage ran with
    std::string figuresJson;   // its report (what `--json` prints today)
    std::string version;       // the Lithoscan version that ran it
};

struct Provenance {
    std::string sessionFolder, sessionDate, operatorName, device, firmware;
    std::string calibrationJson;  // the heads' calibration used ("" when the factory one)
    std::string placementJson;    // the artifact's place on the board: group, centroid, bounds, frame
    std::vector<StageRecord> stages;
};

// A point cloud summary kept beside the mesh (the merged cloud itself is stored too).
struct CloudInfo {
    std::int64_t id = 0;
    std::size_t points = 0;
    std::array<std::size_t, 4> pointsPerHead{};  // A-D
    Bounds bounds;
};

// A named set of per-face labels on one mesh version; each save is a new version.
struct AnnotationSet {
    std::string name = "scars";
    std::vector<std::int32_t> faceLabels;  // one per face of the mesh version
    Legend legend;
};

struct AnnotationVersionInfo {
    std::int64_t id = 0;
    std::string set;
    int version = 0;
    int meshVersion = 0;
    std::size_t faces = 0, labelledFaces = 0;  // labelled: value other than 0
    std::string author, created, note;
};

// How two versions of a set differ: per label value, the faces that gained and lost it.
struct AnnotationDiff {
    std::size_t changedFaces = 0;
    struct Change {
        std::int32_t label = 0;
        std::size_t gained = 0, lost = 0;
    };
    std::vector<Change> changes;  // by label value
};

struct HistoryEntry {
    std::string at, who, action, field, oldValue, newValue;
};

struct CatalogueInfo {
    std::string engine;    // "SQLite" or "PostgreSQL"
    std::string location;  // the path, or the URL without its password
    int schemaVersion = 0;
    std::string createdBy;  // the Lithoscan version that created it
    std::size_t artifacts = 0, meshes = 0, annotationVersions = 0, sessions = 0;
};

// `catalogue check`: the engine's integrity check and the catalogue's own invariants.
struct CheckReport {
    std::vector<std::string> problems;  // empty when all is well
    std::size_t artifactsChecked = 0, meshesChecked = 0, annotationVersionsChecked = 0;
    bool ok() const noexcept { return problems.empty(); }
};

// A metadata filter: field = value (exact), or field ~ value (contains, case-insensitive).
struct Filter {
    std::string field, value;
    bool contains = false;
};

}  // namespace lithoscan::cat
