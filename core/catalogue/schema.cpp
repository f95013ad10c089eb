// The catalogue's schema and its migrations (schema.h). Statements use database.h's dialect
// words ({pk}, {blob}, {double}) so one text serves SQLite and PostgreSQL. Times are ISO 8601
// UTC text on both engines; booleans are 0/1 integers.
#include "catalogue/schema.h"

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <QSqlDatabase>
#include <QStringList>

#include "catalogue/labels.h"

namespace lithoscan::cat::schema {
namespace {

// Version 1 (Lithoscan 0.1): artifacts and their metadata, scan sessions and provenance,
// meshes with versions, merged clouds, annotation sets with versions and legends, history.
const std::vector<std::string> kVersion1 = {
    "CREATE TABLE catalogue_info (key TEXT PRIMARY KEY, value TEXT NOT NULL)",
    "CREATE TABLE collections (id {pk}, name TEXT NOT NULL UNIQUE)",
    "CREATE TABLE artifacts ("
    " id {pk},"
    " collection_id BIGINT NOT NULL REFERENCES collections(id),"
    " inventory TEXT NOT NULL,"
    " site TEXT NOT NULL DEFAULT '', context TEXT NOT NULL DEFAULT '', square TEXT NOT NULL DEFAULT '',"
    " material TEXT NOT NULL DEFAULT '', typology TEXT NOT NULL DEFAULT '', description TEXT NOT NULL DEFAULT '',"
    " finder TEXT NOT NULL DEFAULT '', find_date TEXT NOT NULL DEFAULT '', storage TEXT NOT NULL DEFAULT '',"
    " notes TEXT NOT NULL DEFAULT '',"
    " row_version BIGINT NOT NULL DEFAULT 1,"
    " created TEXT NOT NULL, modified TEXT NOT NULL, modified_by TEXT NOT NULL,"
    " UNIQUE (collection_id, inventory))",
    "CREATE INDEX artifacts_inventory ON artifacts (inventory)",
    "CREATE INDEX artifacts_site ON artifacts (site)",
    "CREATE INDEX artifacts_material ON artifacts (material)",
    "CREATE INDEX artifacts_typology ON artifacts (typology)",
    "CREATE TABLE artifact_fields ("
    " artifact_id BIGINT NOT NULL REFERENCES artifacts(id) ON DELETE CASCADE,"
    " key TEXT NOT NULL, value TEXT NOT NULL,"
    " PRIMARY KEY (artifact_id, key))",
    "CREATE INDEX artifact_fields_key ON artifact_fields (key, value)",
    "CREATE TABLE scan_sessions ("
    " id {pk}, folder TEXT NOT NULL, scanned TEXT NOT NULL DEFAULT '', operator TEXT NOT NULL DEFAULT '',"
    " device TEXT NOT NULL DEFAULT '', firmware TEXT NOT NULL DEFAULT '', calibration TEXT NOT NULL DEFAULT '',"
    " UNIQUE (folder, scanned))",
    "CREATE TABLE meshes ("
    " id {pk},"
    " artifact_id BIGINT NOT NULL REFERENCES artifacts(id) ON DELETE CASCADE,"
    " version INTEGER NOT NULL, is_current INTEGER NOT NULL DEFAULT 0,"
    " vertices BIGINT NOT NULL, faces BIGINT NOT NULL,"
    " min_x {double} NOT NULL, min_y {double} NOT NULL, min_z {double} NOT NULL,"
    " max_x {double} NOT NULL, max_y {double} NOT NULL, max_z {double} NOT NULL,"
    " area {double} NOT NULL, volume {double},"
    " source TEXT NOT NULL, created TEXT NOT NULL, author TEXT NOT NULL,"
    " om_bytes BIGINT NOT NULL, om {blob} NOT NULL,"
    " UNIQUE (artifact_id, version))",
    "CREATE INDEX meshes_current ON meshes (artifact_id, is_current)",
    "CREATE TABLE clouds ("
    " mesh_id BIGINT PRIMARY KEY REFERENCES meshes(id) ON DELETE CASCADE,"
    " points BIGINT NOT NULL, head_a BIGINT NOT NULL, head_b BIGINT NOT NULL, head_c BIGINT NOT NULL, head_d BIGINT NOT NULL,"
    " min_x {double} NOT NULL, min_y {double} NOT NULL, min_z {double} NOT NULL,"
    " max_x {double} NOT NULL, max_y {double} NOT NULL, max_z {double} NOT NULL,"
    " data {blob} NOT NULL)",
    "CREATE TABLE provenance ("
    " mesh_id BIGINT PRIMARY KEY REFERENCES meshes(id) ON DELETE CASCADE,"
    " session_id BIGINT REFERENCES scan_sessions(id),"
    " placement TEXT NOT NULL DEFAULT '', recorded TEXT NOT NULL)",
    "CREATE TABLE processing_stages ("
    " id {pk}, mesh_id BIGINT NOT NULL REFERENCES meshes(id) ON DELETE CASCADE,"
    " seq INTEGER NOT NULL, stage TEXT NOT NULL, options TEXT NOT NULL DEFAULT '', figures TEXT NOT NULL DEFAULT '',"
    " lithoscan_version TEXT NOT NULL)",
    "CREATE TABLE label_classes (key TEXT PRIMARY KEY, title TEXT NOT NULL, colour TEXT NOT NULL)",
    "CREATE TABLE annotation_sets ("
    " id {pk}, artifact_id BIGINT NOT NULL REFERENCES artifacts(id) ON DELETE CASCADE,"
    " name TEXT NOT NULL, UNIQUE (artifact_id, name))",
    "CREATE TABLE annotation_versions ("
    " id {pk}, set_id BIGINT NOT NULL REFERENCES annotation_sets(id) ON DELETE CASCADE,"
    " version INTEGER NOT NULL, mesh_id BIGINT NOT NULL REFERENCES meshes(id),"
    " faces BIGINT NOT NULL, labelled BIGINT NOT NULL, labels {blob} NOT NULL,"
    " author TEXT NOT NULL, created TEXT NOT NULL, note TEXT NOT NULL DEFAULT '',"
    " UNIQUE (set_id, version))",
    "CREATE TABLE annotation_labels ("
    " version_id BIGINT NOT NULL REFERENCES annotation_versions(id) ON DELETE CASCADE,"
    " value INTEGER NOT NULL, class_key TEXT NOT NULL REFERENCES label_classes(key),"
    " scar_number INTEGER NOT NULL DEFAULT 0, removal_order INTEGER NOT NULL DEFAULT 0,"
    " colour INTEGER NOT NULL, name TEXT NOT NULL DEFAULT '',"
    " PRIMARY KEY (version_id, value))",
    "CREATE TABLE history ("
    " id {pk}, artifact_id BIGINT NOT NULL REFERENCES artifacts(id) ON DELETE CASCADE,"
    " at TEXT NOT NULL, who TEXT NOT NULL, action TEXT NOT NULL,"
    " field TEXT NOT NULL DEFAULT '', old_value TEXT NOT NULL DEFAULT '', new_value TEXT NOT NULL DEFAULT '')",
    "CREATE INDEX history_artifact ON history (artifact_id, id)",
};

// A statement marked {postgres} runs on PostgreSQL only (SQLite has nothing to change).
constexpr std::string_view kPostgresOnly = "{postgres} ";

// Version 2 (issue 14, speed): PostgreSQL keeps the blobs out of line without trying to compress
// them (STORAGE EXTERNAL; the default EXTENDED runs pglz over every 16 MB mesh, which gains
// nothing on float positions and half-edge indices). Changes only how new rows are stored;
// existing rows stay readable as they are.
const std::vector<std::string> kVersion2 = {
    "{postgres} ALTER TABLE meshes ALTER COLUMN om SET STORAGE EXTERNAL",
    "{postgres} ALTER TABLE annotation_versions ALTER COLUMN labels SET STORAGE EXTERNAL",
    "{postgres} ALTER TABLE clouds ALTER COLUMN data SET STORAGE EXTERNAL",
};

// Version 3 (issue 14, speed): the OM blob moves out of the meshes row into mesh_blobs. A row is
// one record in SQLite, so any UPDATE of a mesh's columns (is_current, each time a newer version
// is stored) read and rewrote its whole 16 MB blob inside the saving transaction: 85 ms of a
// 300k-triangle store. The blobs are copied once, here; DROP COLUMN needs SQLite 3.35 (Debian 12
// has 3.40). PostgreSQL frees the old column's space at its next VACUUM FULL.
const std::vector<std::string> kVersion3 = {
    "CREATE TABLE mesh_blobs ("
    " mesh_id BIGINT PRIMARY KEY REFERENCES meshes(id) ON DELETE CASCADE,"
    " om {blob} NOT NULL)",
    "{postgres} ALTER TABLE mesh_blobs ALTER COLUMN om SET STORAGE EXTERNAL",
    "INSERT INTO mesh_blobs (mesh_id, om) SELECT id, om FROM meshes",
    "ALTER TABLE meshes DROP COLUMN om",
};

// migrations[N - 1] takes a catalogue to version N (the first one makes it from nothing).
const std::vector<const std::vector<std::string>*> kMigrations = {&kVersion1, &kVersion2, &kVersion3};

void seedLabelClasses(db::Connection& c) {
    constexpr std::array classes{LabelClass::None,    LabelClass::FlakeScar,  LabelClass::Ridge,
                                 LabelClass::Cortex,  LabelClass::Retouch,    LabelClass::Percussion,
                                 LabelClass::Break,   LabelClass::Other,      LabelClass::Filled};
    for (LabelClass cls : classes) {
        c.run("INSERT INTO label_classes (key, title, colour) VALUES (?, ?, ?)",
              {QString::fromUtf8(labelClassKey(cls).data(), static_cast<int>(labelClassKey(cls).size())),
               QString::fromUtf8(labelClassTitle(cls).data(), static_cast<int>(labelClassTitle(cls).size())),
               QStringLiteral("#%1").arg(labelClassColour(cls), 6, 16, QLatin1Char('0'))},
              "recording the label classes");
    }
}

void setInfo(db::Connection& c, const std::string& key, const QString& value) {
    c.run("DELETE FROM catalogue_info WHERE key = ?", {db::qstr(key)}, "recording the catalogue's version");
    c.run("INSERT INTO catalogue_info (key, value) VALUES (?, ?)", {db::qstr(key), value}, "recording the catalogue's version");
}

void applyMigration(db::Connection& c, int toVersion) {
    for (const std::string& sql : *kMigrations.at(static_cast<std::size_t>(toVersion - 1))) {
        const bool postgresOnly = sql.rfind(kPostgresOnly, 0) == 0;
        if (postgresOnly && c.engine() != db::Engine::Postgres) continue;
        c.execDirect(postgresOnly ? sql.substr(kPostgresOnly.size()) : sql,
                     "upgrading the catalogue to schema version " + std::to_string(toVersion));
    }
    if (toVersion == 1) seedLabelClasses(c);
    setInfo(c, "schema_version", QString::number(toVersion));
}

bool hasTable(db::Connection& c, const QString& table) {
    return c.database().tables().contains(table, Qt::CaseInsensitive);
}

}  // namespace

int currentVersion() noexcept { return static_cast<int>(kMigrations.size()); }

int recordedVersion(db::Connection& c) {
    if (!hasTable(c, QStringLiteral("catalogue_info"))) return 0;
    const QVariant app = c.scalar("SELECT value FROM catalogue_info WHERE key = 'application'", {}, "reading the catalogue's version");
    if (app.toString() != QStringLiteral("lithoscan")) return 0;
    const QVariant v = c.scalar("SELECT value FROM catalogue_info WHERE key = 'schema_version'", {}, "reading the catalogue's version");
    bool ok = false;
    const int version = v.toString().toInt(&ok);
    return ok ? version : 0;
}

void createAtVersion(db::Connection& c, int version, const std::string& lithoscanVersion) {
    if (version < 1 || version > currentVersion()) throw InvalidArgument("no schema version " + std::to_string(version));
    if (hasTable(c, QStringLiteral("catalogue_info")) || hasTable(c, QStringLiteral("artifacts")))
        throw SchemaError(c.location().display + " holds a catalogue (or other tables) already");
    c.begin("creating the catalogue");
    try {
        for (int v = 1; v <= version; ++v) applyMigration(c, v);
        setInfo(c, "application", QStringLiteral("lithoscan"));
        setInfo(c, "created_by", db::qstr(lithoscanVersion));
        setInfo(c, "created", db::nowUtc());
        c.commit("creating the catalogue");
    } catch (...) {
        c.rollback();
        throw;
    }
}

void create(db::Connection& c, const std::string& lithoscanVersion) { createAtVersion(c, currentVersion(), lithoscanVersion); }

int verifyAndUpgrade(db::Connection& c) {
    const int found = recordedVersion(c);
    if (found == 0) throw SchemaError(c.location().display + " is not a Lithoscan catalogue (it has no catalogue_info of Lithoscan)");
    if (found > currentVersion()) {
        throw SchemaError(c.location().display + " was written by a newer Lithoscan (schema version " + std::to_string(found) +
                          "; this Lithoscan reads up to " + std::to_string(currentVersion()) + "): update Lithoscan to open it");
    }
    if (found < currentVersion()) {
        c.requireWritable("upgrade it from schema version " + std::to_string(found));
        c.begin("upgrading the catalogue");
        try {
            // Read again inside the write lock: another process may have upgraded meanwhile.
            for (int v = recordedVersion(c) + 1; v <= currentVersion(); ++v) applyMigration(c, v);
            c.commit("upgrading the catalogue");
        } catch (...) {
            c.rollback();
            throw;
        }
    }
    return found;
}

}  // namespace lithoscan::cat::schema
