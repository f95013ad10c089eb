// `catalogue check` (catalogue.h): the engine's own integrity check where it has one (SQLite's
// integrity_check and foreign_key_check), then the catalogue's invariants: the schema version,
// one current mesh per artifact that has meshes, every mesh blob readable with the counts its
// columns record, every annotation version as long as its mesh has faces, every cloud readable.
#include <QSqlQuery>

#include "catalogue/blob_codec.h"
#include "catalogue/catalogue_impl.h"
#include "catalogue/schema.h"
#include "io/om_bytes.h"

namespace lithoscan::cat {

using db::str;

CheckReport Catalogue::check() {
    db::Connection& c = impl_->c;
    CheckReport r;
    if (c.engine() == db::Engine::Sqlite) {
        QSqlQuery q = c.run("PRAGMA integrity_check", {}, "checking the file's integrity");
        while (q.next())
            if (str(q.value(0)) != "ok") r.problems.push_back("SQLite integrity check: " + str(q.value(0)));
        QSqlQuery fk = c.run("PRAGMA foreign_key_check", {}, "checking references");
        while (fk.next()) r.problems.push_back("a row of " + str(fk.value(0)) + " refers to a missing row of " + str(fk.value(2)));
    }
    const int version = schema::recordedVersion(c);
    if (version != schema::currentVersion())
        r.problems.push_back("schema version " + std::to_string(version) + ", expected " + std::to_string(schema::currentVersion()));

    {
        QSqlQuery q = c.run("SELECT a.id, a.inventory, SUM(m.is_current) FROM artifacts a JOIN meshes m ON m.artifact_id = a.id "
                            "GROUP BY a.id, a.inventory HAVING SUM(m.is_current) <> 1",
                            {}, "checking the current meshes");
        while (q.next())
            r.problems.push_back("artifact " + str(q.value(1)) + " has " + str(q.value(2)) + " current meshes (one expected)");
        r.artifactsChecked = static_cast<std::size_t>(c.scalar("SELECT COUNT(*) FROM artifacts", {}, "counting artifacts").toLongLong());
    }
    {
        QSqlQuery q = c.run("SELECT m.id, m.version, a.inventory, m.vertices, m.faces, m.om_bytes, b.om, b.mesh_id FROM meshes m "
                            "JOIN artifacts a ON a.id = m.artifact_id LEFT JOIN mesh_blobs b ON b.mesh_id = m.id ORDER BY m.id",
                            {}, "checking the meshes");
        while (q.next()) {
            ++r.meshesChecked;
            const std::string what = "mesh version " + str(q.value(1)) + " of " + str(q.value(2));
            if (q.value(7).isNull()) {
                r.problems.push_back(what + ": its OM data is missing");
                continue;
            }
            const QByteArray om = q.value(6).toByteArray();
            if (om.size() != q.value(5).toLongLong()) {
                r.problems.push_back(what + ": " + std::to_string(om.size()) + " bytes stored, " + str(q.value(5)) + " recorded");
                continue;
            }
            try {
                const TriMesh mesh = io::readOmBytes(std::string_view(om.constData(), static_cast<std::size_t>(om.size())), what);
                if (mesh.n_vertices() != static_cast<std::size_t>(q.value(3).toLongLong()) ||
                    mesh.n_faces() != static_cast<std::size_t>(q.value(4).toLongLong()))
                    r.problems.push_back(what + ": its counts differ from the recorded ones");
            } catch (const Error& e) {
                r.problems.push_back(what + " does not load: " + e.what());
            }
        }
    }
    {
        QSqlQuery q = c.run("SELECT v.version, s.name, a.inventory, v.faces, m.faces, v.labels FROM annotation_versions v "
                            "JOIN annotation_sets s ON s.id = v.set_id JOIN artifacts a ON a.id = s.artifact_id "
                            "JOIN meshes m ON m.id = v.mesh_id ORDER BY v.id",
                            {}, "checking the annotations");
        while (q.next()) {
            ++r.annotationVersionsChecked;
            const std::string what = "annotation set " + str(q.value(1)) + " version " + str(q.value(0)) + " of " + str(q.value(2));
            if (q.value(3).toLongLong() != q.value(4).toLongLong())
                r.problems.push_back(what + ": " + str(q.value(3)) + " labels on a mesh of " + str(q.value(4)) + " faces");
            if (q.value(5).toByteArray().size() != q.value(3).toLongLong() * 4)
                r.problems.push_back(what + ": its label data is not " + str(q.value(3)) + " labels long");
        }
    }
    {
        QSqlQuery q = c.run("SELECT a.inventory, m.version, cl.points, cl.data FROM clouds cl JOIN meshes m ON m.id = cl.mesh_id "
                            "JOIN artifacts a ON a.id = m.artifact_id",
                            {}, "checking the clouds");
        while (q.next()) {
            const std::string what = "the point cloud of mesh version " + str(q.value(1)) + " of " + str(q.value(0));
            try {
                if (blob::decodeCloud(q.value(3).toByteArray(), what).size() != static_cast<std::size_t>(q.value(2).toLongLong()))
                    r.problems.push_back(what + ": its point count differs from the recorded one");
            } catch (const Error& e) {
                r.problems.push_back(e.what());
            }
        }
    }
    return r;
}

}  // namespace lithoscan::cat
