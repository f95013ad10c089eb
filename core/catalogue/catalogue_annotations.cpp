// Annotation sets in the catalogue (catalogue.h): per-face labels of one mesh version with their
// legend. Each save is a new version, never an overwrite, so any version can be compared with
// another and restored; the legend is kept in rows (annotation_labels) so that a lab can ask
// the catalogue for, say, every flake scar with a removal order.
#include <algorithm>
#include <map>

#include <QSqlQuery>

#include "catalogue/blob_codec.h"
#include "catalogue/pg_binary.h"
#include "catalogue/catalogue_impl.h"

namespace lithoscan::cat {

using db::qstr;
using db::str;
using db::id64;

namespace {

AnnotationVersionInfo readVersionInfo(const QSqlQuery& q, const std::string& set) {
    AnnotationVersionInfo i;
    i.id = q.value(0).toLongLong();
    i.set = set;
    i.version = q.value(1).toInt();
    i.meshVersion = q.value(2).toInt();
    i.faces = static_cast<std::size_t>(q.value(3).toLongLong());
    i.labelledFaces = static_cast<std::size_t>(q.value(4).toLongLong());
    i.author = str(q.value(5));
    i.created = str(q.value(6));
    i.note = str(q.value(7));
    return i;
}

constexpr const char* kVersionColumns =
    "v.id, v.version, m.version, v.faces, v.labelled, v.author, v.created, v.note";

}  // namespace

AnnotationVersionInfo Catalogue::saveAnnotations(std::int64_t artifactId, const AnnotationSet& set, const std::string& note,
                                                 int basedOnVersion, std::optional<int> meshVersion) {
    if (set.name.empty()) throw InvalidArgument("an annotation set needs a name");
    for (const LabelDef& d : set.legend) {
        if (std::count_if(set.legend.begin(), set.legend.end(), [&](const LabelDef& e) { return e.value == d.value; }) > 1)
            throw InvalidArgument("the legend of set " + set.name + " names label " + std::to_string(d.value) + " twice");
    }
    const QByteArray labels = blob::encodeLabels(set.faceLabels);
    const auto labelled = static_cast<std::size_t>(
        std::count_if(set.faceLabels.begin(), set.faceLabels.end(), [](std::int32_t l) { return l != kLabelNone; }));
    AnnotationVersionInfo info;
    impl_->write("saving annotations", [&] {
        db::Connection& c = impl_->c;
        c.run("SELECT id FROM artifacts WHERE id = ?{forupdate}", {id64(artifactId)}, "saving annotations");
        const auto [meshId, mv] = impl_->meshRow(artifactId, meshVersion);
        const auto faces = static_cast<std::size_t>(
            c.scalar("SELECT faces FROM meshes WHERE id = ?", {id64(meshId)}, "reading the mesh's face count").toLongLong());
        if (faces != set.faceLabels.size()) {
            throw InvalidArgument("annotation set " + set.name + " has " + std::to_string(set.faceLabels.size()) +
                                  " labels, but mesh version " + std::to_string(mv) + " of " + impl_->describe(artifactId) + " has " +
                                  std::to_string(faces) + " faces: nothing was saved");
        }
        QVariant setId = c.scalar("SELECT id FROM annotation_sets WHERE artifact_id = ? AND name = ?", {id64(artifactId), qstr(set.name)},
                                  "finding the annotation set");
        if (!setId.isValid())
            setId = c.scalar("INSERT INTO annotation_sets (artifact_id, name) VALUES (?, ?) RETURNING id", {id64(artifactId), qstr(set.name)},
                             "adding the annotation set");
        QSqlQuery newest = c.run("SELECT version, author, created FROM annotation_versions WHERE set_id = ? ORDER BY version DESC LIMIT 1",
                                 {setId}, "numbering the annotation version");
        int latest = 0;
        std::string latestAuthor, latestAt;
        if (newest.next()) {
            latest = newest.value(0).toInt();
            latestAuthor = str(newest.value(1));
            latestAt = str(newest.value(2));
        }
        if (basedOnVersion != 0 && basedOnVersion != latest) {
            throw Conflict("annotation set " + set.name + " of " + impl_->describe(artifactId) + " was saved as version " +
                           std::to_string(latest) + " by " + latestAuthor + " at " + latestAt + " after the version you edited (" +
                           std::to_string(basedOnVersion) + "): nothing was saved; reload it and apply your edits again");
        }
        const QString now = db::nowUtc();
        const std::string insertSql =
            "INSERT INTO annotation_versions (set_id, version, mesh_id, faces, labelled, labels, author, created, note) "
            "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?) RETURNING id";
        const QVariantList insertValues{setId, latest + 1, id64(meshId), QVariant::fromValue<qlonglong>(faces),
                                        QVariant::fromValue<qlonglong>(labelled), labels, qstr(impl_->user), now, qstr(note)};
        const std::string what = "saving annotation set " + set.name;
        std::int64_t versionId = 0;
        if (c.engine() == db::Engine::Postgres) {
            versionId = db::execBinary(c, insertSql, insertValues, what).integer(0, 0);  // the labels in binary (pg_binary.h)
        } else {
            versionId = c.scalar(insertSql, insertValues, what).toLongLong();
        }
        for (const LabelDef& d : set.legend) {
            c.run("INSERT INTO annotation_labels (version_id, value, class_key, scar_number, removal_order, colour, name) "
                  "VALUES (?, ?, ?, ?, ?, ?, ?)",
                  {id64(versionId), d.value, QString::fromUtf8(labelClassKey(d.cls).data(), static_cast<int>(labelClassKey(d.cls).size())),
                   d.scarNumber, d.removalOrder, static_cast<qlonglong>(d.colour), qstr(d.name)},
                  "saving the legend of " + set.name);
        }
        info = {versionId, set.name, latest + 1, mv, faces, labelled, impl_->user, now.toStdString(), note};
        impl_->recordHistory(artifactId, "annotations saved", set.name, latest ? "version " + std::to_string(latest) : "",
                             "version " + std::to_string(latest + 1) + (note.empty() ? "" : ": " + note));
    });
    return info;
}

std::vector<std::string> Catalogue::annotationSets(std::int64_t artifactId) {
    impl_->requireArtifact(artifactId);
    QSqlQuery q = impl_->c.run("SELECT name FROM annotation_sets WHERE artifact_id = ? ORDER BY name", {id64(artifactId)},
                               "listing the annotation sets");
    std::vector<std::string> out;
    while (q.next()) out.push_back(str(q.value(0)));
    return out;
}

std::vector<AnnotationVersionInfo> Catalogue::annotationVersions(std::int64_t artifactId, const std::string& set) {
    impl_->requireArtifact(artifactId);
    QSqlQuery q = impl_->c.run(std::string("SELECT ") + kVersionColumns +
                                   " FROM annotation_versions v JOIN annotation_sets s ON s.id = v.set_id JOIN meshes m ON m.id = v.mesh_id "
                                   "WHERE s.artifact_id = ? AND s.name = ? ORDER BY v.version",
                               {id64(artifactId), qstr(set)}, "listing the annotation versions");
    std::vector<AnnotationVersionInfo> out;
    while (q.next()) out.push_back(readVersionInfo(q, set));
    return out;
}

AnnotationSet Catalogue::loadAnnotations(std::int64_t artifactId, const std::string& set, std::optional<int> version) {
    db::Connection& c = impl_->c;
    std::string sql = "SELECT v.id, v.version, v.faces, v.labels FROM annotation_versions v JOIN annotation_sets s ON s.id = v.set_id "
                      "WHERE s.artifact_id = ? AND s.name = ?";
    QVariantList values{id64(artifactId), qstr(set)};
    if (version) {
        sql += " AND v.version = ?";
        values << *version;
    } else {
        sql += " ORDER BY v.version DESC LIMIT 1";
    }
    const std::string what = "loading annotation set " + set;
    std::int64_t versionId = 0, faces = 0, number = 0;
    db::PgBinaryResult binary;  // PostgreSQL: the labels in binary (pg_binary.h)
    QByteArray labels;
    bool found = false;
    if (c.engine() == db::Engine::Postgres) {
        binary = db::execBinary(c, sql, values, what);
        if ((found = binary.rows() > 0)) {
            versionId = binary.integer(0, 0);
            number = binary.integer(0, 1);
            faces = binary.integer(0, 2);
            const std::string_view bytes = binary.bytes(0, 3);
            labels = QByteArray::fromRawData(bytes.data(), static_cast<qsizetype>(bytes.size()));
        }
    } else {
        QSqlQuery q = c.run(sql, values, what);
        if ((found = q.next())) {
            versionId = q.value(0).toLongLong();
            number = q.value(1).toInt();
            faces = q.value(2).toLongLong();
            labels = q.value(3).toByteArray();
        }
    }
    if (!found) {
        impl_->requireArtifact(artifactId);
        throw NotFound(impl_->describe(artifactId) + " has no annotation set " + set +
                       (version ? " version " + std::to_string(*version) : std::string()));
    }
    AnnotationSet out;
    out.name = set;
    out.faceLabels = blob::decodeLabels(labels, static_cast<std::size_t>(faces),
                                        "annotation set " + set + " version " + std::to_string(number) + " of " +
                                            impl_->describe(artifactId));
    QSqlQuery l = c.run("SELECT value, class_key, scar_number, removal_order, colour, name FROM annotation_labels WHERE version_id = ? "
                        "ORDER BY value",
                        {id64(versionId)}, "loading the legend of " + set);
    while (l.next()) {
        LabelDef d;
        d.value = l.value(0).toInt();
        d.cls = labelClassFromKey(str(l.value(1))).value_or(LabelClass::Other);
        d.scarNumber = l.value(2).toInt();
        d.removalOrder = l.value(3).toInt();
        d.colour = static_cast<std::uint32_t>(l.value(4).toLongLong());
        d.name = str(l.value(5));
        out.legend.push_back(std::move(d));
    }
    return out;
}

AnnotationDiff Catalogue::compareAnnotations(std::int64_t artifactId, const std::string& set, int versionA, int versionB) {
    const AnnotationSet a = loadAnnotations(artifactId, set, versionA);
    const AnnotationSet b = loadAnnotations(artifactId, set, versionB);
    if (a.faceLabels.size() != b.faceLabels.size()) {
        throw InvalidArgument("versions " + std::to_string(versionA) + " and " + std::to_string(versionB) + " of set " + set +
                              " label different mesh versions (" + std::to_string(a.faceLabels.size()) + " and " +
                              std::to_string(b.faceLabels.size()) + " faces)");
    }
    AnnotationDiff diff;
    std::map<std::int32_t, AnnotationDiff::Change> byLabel;
    for (std::size_t f = 0; f < a.faceLabels.size(); ++f) {
        if (a.faceLabels[f] == b.faceLabels[f]) continue;
        ++diff.changedFaces;
        auto& lost = byLabel[a.faceLabels[f]];
        lost.label = a.faceLabels[f];
        ++lost.lost;
        auto& gained = byLabel[b.faceLabels[f]];
        gained.label = b.faceLabels[f];
        ++gained.gained;
    }
    for (auto& [label, change] : byLabel) diff.changes.push_back(change);
    return diff;
}

AnnotationVersionInfo Catalogue::restoreAnnotations(std::int64_t artifactId, const std::string& set, int version) {
    AnnotationVersionInfo info;
    impl_->write("restoring annotations", [&] {
        const AnnotationSet old = loadAnnotations(artifactId, set, version);
        const auto versions = annotationVersions(artifactId, set);
        const auto it = std::find_if(versions.begin(), versions.end(), [&](const AnnotationVersionInfo& v) { return v.version == version; });
        info = saveAnnotations(artifactId, old, "restored from version " + std::to_string(version), 0,
                               it == versions.end() ? std::nullopt : std::optional<int>(it->meshVersion));
    });
    return info;
}

}  // namespace lithoscan::cat
