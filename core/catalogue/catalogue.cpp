// The catalogue: opening, artifacts and their metadata, the history (catalogue.h). Meshes,
// clouds and provenance are in catalogue_meshes.cpp, annotations in catalogue_annotations.cpp,
// the check in catalogue_check.cpp.
#include "catalogue/catalogue.h"

#include <cstdlib>
#include <map>

#include <pwd.h>
#include <unistd.h>

#include <QSqlRecord>

#include "catalogue/catalogue_impl.h"
#include "catalogue/schema.h"

#ifndef LITHOSCAN_VERSION
#define LITHOSCAN_VERSION "unknown"
#endif

namespace lithoscan::cat {

using db::qstr;
using db::str;

namespace {

std::string loginName() {
    if (const char* u = std::getenv("USER"); u && *u) return u;
    if (const passwd* pw = ::getpwuid(::getuid()); pw && pw->pw_name) return pw->pw_name;
    return "unknown";
}

// The column of a standard field ("class" is stored as typology: CLASS is a keyword to some tools).
std::string columnOf(const std::string& field) { return field == "class" ? "typology" : field; }

constexpr const char* kArtifactColumns =
    "a.id, a.inventory, c.name, a.site, a.context, a.square, a.material, a.typology, a.description, a.finder, "
    "a.find_date, a.storage, a.notes, a.row_version, a.created, a.modified, "
    "m.id, m.version, m.vertices, m.faces, m.min_x, m.min_y, m.min_z, m.max_x, m.max_y, m.max_z, m.area, m.volume, "
    "m.source, m.created, m.author";
constexpr const char* kArtifactJoins =
    " FROM artifacts a JOIN collections c ON c.id = a.collection_id"
    " LEFT JOIN meshes m ON m.artifact_id = a.id AND m.is_current = 1";

ArtifactRow readArtifactRow(const QSqlQuery& q) {
    ArtifactRow r;
    r.id = q.value(0).toLongLong();
    ArtifactMetadata& m = r.meta;
    m.inventory = str(q.value(1));
    m.collection = str(q.value(2));
    m.site = str(q.value(3));
    m.context = str(q.value(4));
    m.square = str(q.value(5));
    m.material = str(q.value(6));
    m.typology = str(q.value(7));
    m.description = str(q.value(8));
    m.finder = str(q.value(9));
    m.findDate = str(q.value(10));
    m.storage = str(q.value(11));
    m.notes = str(q.value(12));
    r.rowVersion = q.value(13).toLongLong();
    r.created = str(q.value(14));
    r.modified = str(q.value(15));
    if (!q.value(16).isNull()) {
        MeshInfo mi;
        mi.id = q.value(16).toLongLong();
        mi.version = q.value(17).toInt();
        mi.current = true;
        mi.vertices = static_cast<std::size_t>(q.value(18).toLongLong());
        mi.faces = static_cast<std::size_t>(q.value(19).toLongLong());
        for (int k = 0; k < 3; ++k) {
            mi.bounds.min[k] = q.value(20 + k).toDouble();
            mi.bounds.max[k] = q.value(23 + k).toDouble();
        }
        mi.area = q.value(26).toDouble();
        if (!q.value(27).isNull()) mi.volume = q.value(27).toDouble();
        mi.source = str(q.value(28));
        mi.created = str(q.value(29));
        mi.author = str(q.value(30));
        r.currentMesh = mi;
    }
    return r;
}

// LIKE's wildcards in a user's text are matched literally.
QString likePattern(const std::string& text) {
    QString t = qstr(text).toLower();
    t.replace(QLatin1Char('\\'), QStringLiteral("\\\\")).replace(QLatin1Char('%'), QStringLiteral("\\%")).replace(QLatin1Char('_'), QStringLiteral("\\_"));
    return QLatin1Char('%') + t + QLatin1Char('%');
}

// The WHERE clause of filters, with their values in order.
std::string whereClause(const std::vector<Filter>& filters, QVariantList& values) {
    std::string where;
    for (const Filter& f : filters) {
        if (f.field.empty()) throw InvalidArgument("a filter needs a field name (FIELD=VALUE)");
        where += where.empty() ? " WHERE " : " AND ";
        std::string column;
        if (f.field == "collection") column = "c.name";
        else if (isStandardField(f.field)) column = "a." + columnOf(f.field);
        if (!column.empty()) {
            where += f.contains ? "LOWER(" + column + ") LIKE ? ESCAPE '\\'" : column + " = ?";
        } else {
            where += std::string("EXISTS (SELECT 1 FROM artifact_fields f WHERE f.artifact_id = a.id AND f.key = ? AND ") +
                     (f.contains ? "LOWER(f.value) LIKE ? ESCAPE '\\')" : "f.value = ?)");
            values << qstr(f.field);
        }
        values << (f.contains ? QVariant(likePattern(f.value)) : QVariant(qstr(f.value)));
    }
    return where;
}

}  // namespace

const char* lithoscanVersion() noexcept { return LITHOSCAN_VERSION; }

Catalogue::Impl::Impl(const db::Location& where, const OpenOptions& options, bool mustExist)
    : c(where, options, mustExist), user(options.user.empty() ? loginName() : options.user) {}

void Catalogue::Impl::write(const std::string& what, const std::function<void()>& work) {
    c.requireWritable(what);
    c.begin(what);
    try {
        work();
        c.commit(what);
    } catch (...) {
        // Only the outermost level rolls back; an inner failure propagates to it.
        if (c.depth() == 1) c.rollback();
        else c.commit(what);  // leaves the outer transaction to decide
        throw;
    }
}

void Catalogue::Impl::recordHistory(std::int64_t artifactId, const std::string& action, const std::string& field,
                                    const std::string& oldValue, const std::string& newValue) {
    c.run("INSERT INTO history (artifact_id, at, who, action, field, old_value, new_value) VALUES (?, ?, ?, ?, ?, ?, ?)",
          {QVariant::fromValue<qlonglong>(artifactId), db::nowUtc(), qstr(user), qstr(action), qstr(field), qstr(oldValue),
           qstr(newValue)},
          "recording the change in the history");
}

std::string Catalogue::Impl::describe(std::int64_t artifactId) {
    const QVariant inv = c.scalar("SELECT inventory FROM artifacts WHERE id = ?", {QVariant::fromValue<qlonglong>(artifactId)},
                                  "reading an artifact");
    return inv.isValid() ? str(inv) : "artifact " + std::to_string(artifactId);
}

void Catalogue::Impl::requireArtifact(std::int64_t artifactId) {
    const QVariant id = c.scalar("SELECT id FROM artifacts WHERE id = ?", {QVariant::fromValue<qlonglong>(artifactId)}, "reading an artifact");
    if (!id.isValid()) throw NotFound("no artifact " + std::to_string(artifactId) + " in the catalogue");
}

std::pair<std::int64_t, int> Catalogue::Impl::meshRow(std::int64_t artifactId, std::optional<int> version) {
    QSqlQuery q = version ? c.run("SELECT id, version FROM meshes WHERE artifact_id = ? AND version = ?",
                                  {QVariant::fromValue<qlonglong>(artifactId), *version}, "reading a mesh")
                          : c.run("SELECT id, version FROM meshes WHERE artifact_id = ? AND is_current = 1",
                                  {QVariant::fromValue<qlonglong>(artifactId)}, "reading a mesh");
    if (!q.next()) {
        requireArtifact(artifactId);
        throw NotFound(version ? describe(artifactId) + " has no mesh version " + std::to_string(*version)
                               : describe(artifactId) + " has no mesh yet");
    }
    return {q.value(0).toLongLong(), q.value(1).toInt()};
}

int Catalogue::currentSchemaVersion() noexcept { return schema::currentVersion(); }

bool Catalogue::isServerLocation(const std::string& location) {
    return location.rfind("postgresql://", 0) == 0 || location.rfind("postgres://", 0) == 0;
}

Catalogue::Catalogue(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Catalogue::Catalogue(Catalogue&&) noexcept = default;
Catalogue& Catalogue::operator=(Catalogue&&) noexcept = default;
Catalogue::~Catalogue() = default;

Catalogue Catalogue::create(const std::string& location, const OpenOptions& options) {
    const db::Location where = db::parseLocation(location);
    if (options.readOnly) throw InvalidArgument("a catalogue cannot be created read-only");
    auto impl = std::make_unique<Impl>(where, options, /*mustExist=*/where.engine == db::Engine::Postgres);
    try {
        schema::create(impl->c, lithoscanVersion());
    } catch (...) {
        if (where.engine == db::Engine::Sqlite) {
            impl.reset();
            std::error_code ec;
            for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(where.path + suffix, ec);
        }
        throw;
    }
    return Catalogue(std::move(impl));
}

Catalogue Catalogue::open(const std::string& location, const OpenOptions& options) {
    auto impl = std::make_unique<Impl>(db::parseLocation(location), options, /*mustExist=*/true);
    schema::verifyAndUpgrade(impl->c);
    return Catalogue(std::move(impl));
}

const std::string& Catalogue::user() const noexcept { return impl_->user; }

CatalogueInfo Catalogue::info() {
    db::Connection& c = impl_->c;
    CatalogueInfo i;
    i.engine = c.engine() == db::Engine::Sqlite ? "SQLite" : "PostgreSQL";
    i.location = c.location().display;
    i.schemaVersion = schema::recordedVersion(c);
    i.createdBy = str(c.scalar("SELECT value FROM catalogue_info WHERE key = 'created_by'", {}, "reading the catalogue"));
    const auto count = [&](const char* sql) {
        return static_cast<std::size_t>(c.scalar(sql, {}, "counting the catalogue's rows").toLongLong());
    };
    i.artifacts = count("SELECT COUNT(*) FROM artifacts");
    i.meshes = count("SELECT COUNT(*) FROM meshes");
    i.annotationVersions = count("SELECT COUNT(*) FROM annotation_versions");
    i.sessions = count("SELECT COUNT(*) FROM scan_sessions");
    return i;
}

void Catalogue::transaction(const std::function<void()>& work) { impl_->write("saving", work); }

std::int64_t Catalogue::addArtifact(const ArtifactMetadata& meta) {
    if (meta.inventory.empty()) throw InvalidArgument("an artifact needs an inventory number");
    std::int64_t id = 0;
    impl_->write("adding " + meta.inventory, [&] {
        db::Connection& c = impl_->c;
        QVariant collection = c.scalar("SELECT id FROM collections WHERE name = ?", {qstr(meta.collection)}, "finding the collection");
        if (!collection.isValid())
            collection = c.scalar("INSERT INTO collections (name) VALUES (?) RETURNING id", {qstr(meta.collection)}, "adding the collection");
        const QVariant existing = c.scalar("SELECT id FROM artifacts WHERE collection_id = ? AND inventory = ?",
                                           {collection, qstr(meta.inventory)}, "checking the inventory number");
        if (existing.isValid()) {
            throw Conflict("inventory number " + meta.inventory + " is already in " +
                           (meta.collection.empty() ? std::string("the catalogue") : "collection " + meta.collection));
        }
        const QString now = db::nowUtc();
        id = c.scalar("INSERT INTO artifacts (collection_id, inventory, site, context, square, material, typology, description, "
                      "finder, find_date, storage, notes, row_version, created, modified, modified_by) "
                      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, 1, ?, ?, ?) RETURNING id",
                      {collection, qstr(meta.inventory), qstr(meta.site), qstr(meta.context), qstr(meta.square), qstr(meta.material),
                       qstr(meta.typology), qstr(meta.description), qstr(meta.finder), qstr(meta.findDate), qstr(meta.storage),
                       qstr(meta.notes), now, now, qstr(impl_->user)},
                      "adding " + meta.inventory)
                 .toLongLong();
        for (const auto& [key, value] : meta.fields) {
            if (value.empty()) continue;
            c.run("INSERT INTO artifact_fields (artifact_id, key, value) VALUES (?, ?, ?)",
                  {QVariant::fromValue<qlonglong>(id), qstr(key), qstr(value)}, "adding the field " + key);
        }
        impl_->recordHistory(id, "created", "", "", meta.inventory);
    });
    return id;
}

std::optional<std::int64_t> Catalogue::findArtifact(const std::string& inventory, const std::string& collection) {
    db::Connection& c = impl_->c;
    QSqlQuery q = collection.empty()
                      ? c.run("SELECT a.id, c.name FROM artifacts a JOIN collections c ON c.id = a.collection_id WHERE a.inventory = ?",
                              {qstr(inventory)}, "finding " + inventory)
                      : c.run("SELECT a.id, c.name FROM artifacts a JOIN collections c ON c.id = a.collection_id "
                              "WHERE a.inventory = ? AND c.name = ?",
                              {qstr(inventory), qstr(collection)}, "finding " + inventory);
    std::vector<std::pair<std::int64_t, std::string>> found;
    while (q.next()) found.emplace_back(q.value(0).toLongLong(), str(q.value(1)));
    if (found.empty()) return std::nullopt;
    if (found.size() > 1) {
        std::string names;
        for (const auto& f : found) names += (names.empty() ? "" : ", ") + (f.second.empty() ? std::string("(none)") : f.second);
        throw InvalidArgument("inventory number " + inventory + " is in several collections (" + names + "): name the collection");
    }
    return found.front().first;
}

ArtifactRow Catalogue::artifact(const std::string& inventory, const std::string& collection) {
    const auto id = findArtifact(inventory, collection);
    if (!id) {
        throw NotFound("no artifact with inventory number " + inventory +
                       (collection.empty() ? std::string() : " in collection " + collection) + " in the catalogue");
    }
    return artifactById(*id);
}

ArtifactRow Catalogue::artifactById(std::int64_t id) {
    db::Connection& c = impl_->c;
    QSqlQuery q = c.run(std::string("SELECT ") + kArtifactColumns + kArtifactJoins + " WHERE a.id = ?",
                        {QVariant::fromValue<qlonglong>(id)}, "reading an artifact");
    if (!q.next()) throw NotFound("no artifact " + std::to_string(id) + " in the catalogue");
    ArtifactRow row = readArtifactRow(q);
    QSqlQuery f = c.run("SELECT key, value FROM artifact_fields WHERE artifact_id = ? ORDER BY key",
                        {QVariant::fromValue<qlonglong>(id)}, "reading an artifact's fields");
    while (f.next()) row.meta.fields[str(f.value(0))] = str(f.value(1));
    return row;
}

std::vector<ArtifactRow> Catalogue::list(const std::vector<Filter>& filters) {
    db::Connection& c = impl_->c;
    QVariantList values;
    const std::string where = whereClause(filters, values);
    std::vector<ArtifactRow> rows;
    std::map<std::int64_t, std::size_t> index;
    {
        QSqlQuery q = c.run(std::string("SELECT ") + kArtifactColumns + kArtifactJoins + where + " ORDER BY c.name, a.inventory",
                            values, "listing the artifacts");
        while (q.next()) {
            rows.push_back(readArtifactRow(q));
            index.emplace(rows.back().id, rows.size() - 1);
        }
    }
    if (rows.empty()) return rows;
    QSqlQuery f = c.run("SELECT fa.artifact_id, fa.key, fa.value FROM artifact_fields fa WHERE fa.artifact_id IN "
                        "(SELECT a.id FROM artifacts a JOIN collections c ON c.id = a.collection_id" + where + ")",
                        values, "listing the artifacts' fields");
    while (f.next()) {
        const auto it = index.find(f.value(0).toLongLong());
        if (it != index.end()) rows[it->second].meta.fields[str(f.value(1))] = str(f.value(2));
    }
    return rows;
}

std::int64_t Catalogue::editArtifact(std::int64_t id, const std::vector<std::pair<std::string, std::string>>& changes,
                                     std::int64_t basedOnRowVersion) {
    std::int64_t newVersion = 0;
    impl_->write("editing " + impl_->describe(id), [&] {
        db::Connection& c = impl_->c;
        QSqlQuery lock = c.run("SELECT row_version, modified, modified_by FROM artifacts WHERE id = ?{forupdate}",
                               {QVariant::fromValue<qlonglong>(id)}, "reading the artifact to edit");
        if (!lock.next()) throw NotFound("no artifact " + std::to_string(id) + " in the catalogue");
        const std::int64_t current = lock.value(0).toLongLong();
        if (basedOnRowVersion != 0 && basedOnRowVersion != current) {
            throw Conflict(impl_->describe(id) + " was changed by " + str(lock.value(2)) + " at " + str(lock.value(1)) +
                           " (row version " + std::to_string(current) + ") after the version you edited (" +
                           std::to_string(basedOnRowVersion) + "): nothing was saved; reload it and edit again");
        }
        const ArtifactRow before = artifactById(id);
        bool changed = false;
        for (const auto& [field, value] : changes) {
            const std::string old = fieldValue(before.meta, field);
            if (old == value) continue;
            changed = true;
            if (field == "inventory") {
                if (value.empty()) throw InvalidArgument("an artifact needs an inventory number");
                const QVariant clash = c.scalar(
                    "SELECT a.id FROM artifacts a WHERE a.inventory = ? AND a.collection_id = "
                    "(SELECT collection_id FROM artifacts WHERE id = ?) AND a.id <> ?",
                    {qstr(value), QVariant::fromValue<qlonglong>(id), QVariant::fromValue<qlonglong>(id)}, "checking the inventory number");
                if (clash.isValid()) throw Conflict("inventory number " + value + " is already in the collection");
                c.run("UPDATE artifacts SET inventory = ? WHERE id = ?", {qstr(value), QVariant::fromValue<qlonglong>(id)}, "renumbering");
            } else if (field == "collection") {
                QVariant coll = c.scalar("SELECT id FROM collections WHERE name = ?", {qstr(value)}, "finding the collection");
                if (!coll.isValid())
                    coll = c.scalar("INSERT INTO collections (name) VALUES (?) RETURNING id", {qstr(value)}, "adding the collection");
                const QVariant clash = c.scalar("SELECT id FROM artifacts WHERE collection_id = ? AND inventory = ? AND id <> ?",
                                                {coll, qstr(before.meta.inventory), QVariant::fromValue<qlonglong>(id)},
                                                "checking the inventory number");
                if (clash.isValid()) throw Conflict("inventory number " + before.meta.inventory + " is already in collection " + value);
                c.run("UPDATE artifacts SET collection_id = ? WHERE id = ?", {coll, QVariant::fromValue<qlonglong>(id)}, "moving the artifact");
            } else if (isStandardField(field)) {
                c.run("UPDATE artifacts SET " + columnOf(field) + " = ? WHERE id = ?", {qstr(value), QVariant::fromValue<qlonglong>(id)},
                      "setting " + field);
            } else {
                if (field.empty()) throw InvalidArgument("a field needs a name (FIELD=VALUE)");
                c.run("DELETE FROM artifact_fields WHERE artifact_id = ? AND key = ?", {QVariant::fromValue<qlonglong>(id), qstr(field)},
                      "setting " + field);
                if (!value.empty())
                    c.run("INSERT INTO artifact_fields (artifact_id, key, value) VALUES (?, ?, ?)",
                          {QVariant::fromValue<qlonglong>(id), qstr(field), qstr(value)}, "setting " + field);
            }
            impl_->recordHistory(id, "edited", field, old, value);
        }
        newVersion = current;
        if (!changed) return;
        QSqlQuery bump = c.run("UPDATE artifacts SET row_version = row_version + 1, modified = ?, modified_by = ? "
                               "WHERE id = ? AND row_version = ?",
                               {db::nowUtc(), qstr(impl_->user), QVariant::fromValue<qlonglong>(id), QVariant::fromValue<qlonglong>(current)},
                               "saving the edit");
        if (bump.numRowsAffected() != 1) throw Conflict(impl_->describe(id) + " was changed by another user meanwhile: nothing was saved");
        newVersion = current + 1;
    });
    return newVersion;
}

std::vector<HistoryEntry> Catalogue::history(std::int64_t artifactId) {
    impl_->requireArtifact(artifactId);
    QSqlQuery q = impl_->c.run("SELECT at, who, action, field, old_value, new_value FROM history WHERE artifact_id = ? ORDER BY id",
                               {QVariant::fromValue<qlonglong>(artifactId)}, "reading the history");
    std::vector<HistoryEntry> out;
    while (q.next())
        out.push_back({str(q.value(0)), str(q.value(1)), str(q.value(2)), str(q.value(3)), str(q.value(4)), str(q.value(5))});
    return out;
}

}  // namespace lithoscan::cat
