// Mesh versions, merged clouds and provenance in the catalogue (catalogue.h). A mesh is stored
// in OpenMesh's OM format (io/om_bytes.h) with its persistent properties (the face labels), its
// size figures in columns so that listing never opens a blob. Storing makes the new version
// current; earlier versions stay.
#include <algorithm>
#include <cmath>

#include <QSqlQuery>

#include "catalogue/blob_codec.h"
#include "catalogue/pg_binary.h"
#include "catalogue/catalogue_impl.h"
#include "io/om_bytes.h"

namespace lithoscan::cat {

using db::qstr;
using db::str;
using db::id64;

namespace {

struct MeshFigures {
    Bounds bounds;
    double area = 0;
    std::optional<double> volume;
};

// Bounding box, area, and the enclosed volume (divergence theorem) when no edge is open.
MeshFigures measure(const TriMesh& mesh) {
    MeshFigures m;
    bool first = true;
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        for (int k = 0; k < 3; ++k) {
            m.bounds.min[k] = first ? p[k] : std::min<double>(m.bounds.min[k], p[k]);
            m.bounds.max[k] = first ? p[k] : std::max<double>(m.bounds.max[k], p[k]);
        }
        first = false;
    }
    double volume6 = 0;
    bool closed = mesh.n_faces() > 0;
    for (auto f : mesh.faces()) {
        auto h = mesh.halfedge_handle(f);
        const auto a = mesh.point(mesh.to_vertex_handle(h));
        h = mesh.next_halfedge_handle(h);
        const auto b = mesh.point(mesh.to_vertex_handle(h));
        h = mesh.next_halfedge_handle(h);
        const auto c = mesh.point(mesh.to_vertex_handle(h));
        const OpenMesh::Vec3d da(a[0], a[1], a[2]), db(b[0], b[1], b[2]), dc(c[0], c[1], c[2]);
        m.area += 0.5 * ((db - da) % (dc - da)).norm();
        volume6 += (da | (db % dc));
    }
    for (auto h : mesh.halfedges()) {
        if (mesh.is_boundary(h)) {
            closed = false;
            break;
        }
    }
    if (closed) m.volume = std::abs(volume6) / 6.0;
    return m;
}

MeshInfo readMeshInfo(const QSqlQuery& q) {
    MeshInfo mi;
    mi.id = q.value(0).toLongLong();
    mi.version = q.value(1).toInt();
    mi.current = q.value(2).toInt() != 0;
    mi.vertices = static_cast<std::size_t>(q.value(3).toLongLong());
    mi.faces = static_cast<std::size_t>(q.value(4).toLongLong());
    for (int k = 0; k < 3; ++k) {
        mi.bounds.min[k] = q.value(5 + k).toDouble();
        mi.bounds.max[k] = q.value(8 + k).toDouble();
    }
    mi.area = q.value(11).toDouble();
    if (!q.value(12).isNull()) mi.volume = q.value(12).toDouble();
    mi.source = str(q.value(13));
    mi.created = str(q.value(14));
    mi.author = str(q.value(15));
    return mi;
}

constexpr const char* kMeshColumns =
    "id, version, is_current, vertices, faces, min_x, min_y, min_z, max_x, max_y, max_z, area, volume, source, created, author";

std::array<std::size_t, 4> pointsPerHead(const PointCloud& cloud) {
    std::array<std::size_t, 4> n{};
    if (cloud.hasHeads())
        for (Head h : cloud.heads())
            if (static_cast<int>(h) < kHeadCount) ++n[static_cast<std::size_t>(h)];
    return n;
}

}  // namespace

MeshInfo Catalogue::storeMesh(std::int64_t artifactId, const TriMesh& mesh, const std::string& source) {
    // The work that needs no lock is done before the transaction, so that another writer waits
    // only for the database's part.
    const std::string om = io::writeOmBytes(mesh, [] {
        WriteOptions o;
        o.writeNormals = false;  // recomputed on loading: a third of the blob otherwise
        return o;
    }());
    const MeshFigures figures = measure(mesh);
    MeshInfo info;
    impl_->write("storing a mesh", [&] {
        db::Connection& c = impl_->c;
        QSqlQuery lock = c.run("SELECT id FROM artifacts WHERE id = ?{forupdate}", {id64(artifactId)}, "storing a mesh");
        if (!lock.next()) throw NotFound("no artifact " + std::to_string(artifactId) + " in the catalogue");
        const int version = c.scalar("SELECT COALESCE(MAX(version), 0) FROM meshes WHERE artifact_id = ?", {id64(artifactId)},
                                     "numbering the mesh version").toInt() + 1;
        c.run("UPDATE meshes SET is_current = 0 WHERE artifact_id = ? AND is_current = 1", {id64(artifactId)}, "storing a mesh");
        const QString now = db::nowUtc();
        const std::string sql =
            "INSERT INTO meshes (artifact_id, version, is_current, vertices, faces, min_x, min_y, min_z, max_x, max_y, max_z, "
            "area, volume, source, created, author, om_bytes) VALUES (?, ?, 1, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
            "RETURNING id";
        QVariantList values{id64(artifactId), version, QVariant::fromValue<qlonglong>(mesh.n_vertices()),
                            QVariant::fromValue<qlonglong>(mesh.n_faces()), figures.bounds.min[0],
                            figures.bounds.min[1], figures.bounds.min[2], figures.bounds.max[0],
                            figures.bounds.max[1], figures.bounds.max[2], figures.area,
                            figures.volume ? QVariant(*figures.volume) : QVariant(QMetaType(QMetaType::Double)),
                            qstr(source), now, qstr(impl_->user), QVariant::fromValue<qlonglong>(om.size())};
        const std::string what = "storing the mesh of " + impl_->describe(artifactId);
        info.id = c.scalar(sql, values, what).toLongLong();
        // The blob in a row of its own (schema version 3), so that marking this version not
        // current later rewrites a small row, not 16 MB.
        const std::string blobSql = "INSERT INTO mesh_blobs (mesh_id, om) VALUES (?, ?)";
        const QVariantList blobValues{id64(info.id), QByteArray::fromRawData(om.data(), static_cast<qsizetype>(om.size()))};
        if (c.engine() == db::Engine::Postgres) {
            db::execBinary(c, blobSql, blobValues, what);  // the blob in binary (pg_binary.h)
        } else {
            c.run(blobSql, blobValues, what);
        }
        info.version = version;
        info.current = true;
        info.vertices = mesh.n_vertices();
        info.faces = mesh.n_faces();
        info.bounds = figures.bounds;
        info.area = figures.area;
        info.volume = figures.volume;
        info.source = source;
        info.created = now.toStdString();
        info.author = impl_->user;
        impl_->recordHistory(artifactId, "mesh stored", "mesh", "", "version " + std::to_string(version) + " (" + source + ")");
    });
    return info;
}

std::vector<MeshInfo> Catalogue::meshVersions(std::int64_t artifactId) {
    impl_->requireArtifact(artifactId);
    QSqlQuery q = impl_->c.run(std::string("SELECT ") + kMeshColumns + " FROM meshes WHERE artifact_id = ? ORDER BY version",
                               {id64(artifactId)}, "listing the mesh versions");
    std::vector<MeshInfo> out;
    while (q.next()) out.push_back(readMeshInfo(q));
    return out;
}

TriMesh Catalogue::loadMesh(std::int64_t artifactId, std::optional<int> version) {
    const auto [meshId, v] = impl_->meshRow(artifactId, version);
    const std::string what = "mesh version " + std::to_string(v) + " of " + impl_->describe(artifactId);
    const std::string sql = "SELECT b.om, m.faces, m.vertices FROM meshes m JOIN mesh_blobs b ON b.mesh_id = m.id WHERE m.id = ?";
    // PostgreSQL: the blob in binary, read where libpq received it; SQLite: Qt's copy of it.
    db::PgBinaryResult binary;
    QByteArray copy;
    std::string_view bytes;
    std::int64_t faces = 0, vertices = 0;
    if (impl_->c.engine() == db::Engine::Postgres) {
        binary = db::execBinary(impl_->c, sql, {id64(meshId)}, "loading a mesh");
        if (binary.rows() == 0) throw NotFound("mesh " + std::to_string(meshId) + " vanished while it was read");
        bytes = binary.bytes(0, 0);
        faces = binary.integer(0, 1);
        vertices = binary.integer(0, 2);
    } else {
        QSqlQuery q = impl_->c.run(sql, {id64(meshId)}, "loading a mesh");
        if (!q.next()) throw NotFound("mesh " + std::to_string(meshId) + " vanished while it was read");
        copy = q.value(0).toByteArray();
        bytes = std::string_view(copy.constData(), static_cast<std::size_t>(copy.size()));
        faces = q.value(1).toLongLong();
        vertices = q.value(2).toLongLong();
    }
    TriMesh mesh;
    try {
        mesh = io::readOmBytes(bytes, what);
    } catch (const IoError& e) {
        throw CatalogueError("the stored " + what + " is damaged (" + e.message() + "); an earlier version may still load");
    }
    if (mesh.n_faces() != static_cast<std::size_t>(faces) || mesh.n_vertices() != static_cast<std::size_t>(vertices)) {
        throw CatalogueError("the stored " + what + " is damaged: it holds " + std::to_string(mesh.n_faces()) + " faces and " +
                             std::to_string(mesh.n_vertices()) + " vertices, the catalogue recorded " + std::to_string(faces) +
                             " and " + std::to_string(vertices));
    }
    return mesh;
}

void Catalogue::setCurrentMesh(std::int64_t artifactId, int version) {
    impl_->write("choosing the current mesh", [&] {
        const auto [meshId, v] = impl_->meshRow(artifactId, version);
        const auto [oldId, oldVersion] = impl_->meshRow(artifactId, std::nullopt);
        if (oldId == meshId) return;
        impl_->c.run("UPDATE meshes SET is_current = 0 WHERE artifact_id = ?", {id64(artifactId)}, "choosing the current mesh");
        impl_->c.run("UPDATE meshes SET is_current = 1 WHERE id = ?", {id64(meshId)}, "choosing the current mesh");
        impl_->recordHistory(artifactId, "current mesh", "mesh", "version " + std::to_string(oldVersion), "version " + std::to_string(v));
    });
}

CloudInfo Catalogue::storeCloud(std::int64_t artifactId, const PointCloud& cloud) {
    const QByteArray data = blob::encodeCloud(cloud);
    const Aabb box = cloud.bounds();
    CloudInfo info;
    info.points = cloud.size();
    info.pointsPerHead = pointsPerHead(cloud);
    for (int k = 0; k < 3; ++k) {
        info.bounds.min[k] = cloud.empty() ? 0 : box.min[k];
        info.bounds.max[k] = cloud.empty() ? 0 : box.max[k];
    }
    impl_->write("storing the point cloud", [&] {
        const auto [meshId, v] = impl_->meshRow(artifactId, std::nullopt);
        impl_->c.run("DELETE FROM clouds WHERE mesh_id = ?", {id64(meshId)}, "storing the point cloud");
        QVariantList values{id64(meshId), QVariant::fromValue<qlonglong>(info.points)};
        for (std::size_t n : info.pointsPerHead) values << QVariant::fromValue<qlonglong>(n);
        for (double b : info.bounds.min) values << b;
        for (double b : info.bounds.max) values << b;
        values << data;
        impl_->c.run("INSERT INTO clouds (mesh_id, points, head_a, head_b, head_c, head_d, min_x, min_y, min_z, max_x, max_y, max_z, data) "
                     "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                     values, "storing the point cloud of " + impl_->describe(artifactId));
        info.id = meshId;
    });
    return info;
}

std::optional<CloudInfo> Catalogue::cloudInfo(std::int64_t artifactId, std::optional<int> meshVersion) {
    const auto [meshId, v] = impl_->meshRow(artifactId, meshVersion);
    QSqlQuery q = impl_->c.run("SELECT points, head_a, head_b, head_c, head_d, min_x, min_y, min_z, max_x, max_y, max_z FROM clouds "
                               "WHERE mesh_id = ?",
                               {id64(meshId)}, "reading the point cloud");
    if (!q.next()) return std::nullopt;
    CloudInfo info;
    info.id = meshId;
    info.points = static_cast<std::size_t>(q.value(0).toLongLong());
    for (int h = 0; h < 4; ++h) info.pointsPerHead[static_cast<std::size_t>(h)] = static_cast<std::size_t>(q.value(1 + h).toLongLong());
    for (int k = 0; k < 3; ++k) {
        info.bounds.min[static_cast<std::size_t>(k)] = q.value(5 + k).toDouble();
        info.bounds.max[static_cast<std::size_t>(k)] = q.value(8 + k).toDouble();
    }
    return info;
}

PointCloud Catalogue::loadCloud(std::int64_t artifactId, std::optional<int> meshVersion) {
    const auto [meshId, v] = impl_->meshRow(artifactId, meshVersion);
    QSqlQuery q = impl_->c.run("SELECT data, points FROM clouds WHERE mesh_id = ?", {id64(meshId)}, "loading the point cloud");
    const std::string what = "the point cloud of mesh version " + std::to_string(v) + " of " + impl_->describe(artifactId);
    if (!q.next()) throw NotFound(what + " is not in the catalogue");
    PointCloud cloud = blob::decodeCloud(q.value(0).toByteArray(), what);
    if (cloud.size() != static_cast<std::size_t>(q.value(1).toLongLong()))
        throw CatalogueError(what + " is damaged: its point count differs from the recorded one");
    return cloud;
}

void Catalogue::storeProvenance(std::int64_t artifactId, const Provenance& p) {
    impl_->write("storing the provenance", [&] {
        db::Connection& c = impl_->c;
        const auto [meshId, v] = impl_->meshRow(artifactId, std::nullopt);
        QVariant session;
        if (!p.sessionFolder.empty()) {
            session = c.scalar("SELECT id FROM scan_sessions WHERE folder = ? AND scanned = ?", {qstr(p.sessionFolder), qstr(p.sessionDate)},
                               "finding the scan session");
            if (!session.isValid()) {
                session = c.scalar("INSERT INTO scan_sessions (folder, scanned, operator, device, firmware, calibration) "
                                   "VALUES (?, ?, ?, ?, ?, ?) RETURNING id",
                                   {qstr(p.sessionFolder), qstr(p.sessionDate), qstr(p.operatorName), qstr(p.device), qstr(p.firmware),
                                    qstr(p.calibrationJson)},
                                   "recording the scan session");
            }
        }
        c.run("DELETE FROM processing_stages WHERE mesh_id = ?", {id64(meshId)}, "storing the provenance");
        c.run("DELETE FROM provenance WHERE mesh_id = ?", {id64(meshId)}, "storing the provenance");
        c.run("INSERT INTO provenance (mesh_id, session_id, placement, recorded) VALUES (?, ?, ?, ?)",
              {id64(meshId), session.isValid() ? session : QVariant(QMetaType(QMetaType::LongLong)), qstr(p.placementJson), db::nowUtc()},
              "storing the provenance");
        int seq = 0;
        for (const StageRecord& s : p.stages) {
            c.run("INSERT INTO processing_stages (mesh_id, seq, stage, options, figures, lithoscan_version) VALUES (?, ?, ?, ?, ?, ?)",
                  {id64(meshId), ++seq, qstr(s.stage), qstr(s.optionsJson), qstr(s.figuresJson),
                   qstr(s.version.empty() ? std::string(lithoscanVersion()) : s.version)},
                  "storing the stage " + s.stage);
        }
    });
}

std::optional<Provenance> Catalogue::provenance(std::int64_t artifactId, std::optional<int> meshVersion) {
    db::Connection& c = impl_->c;
    const auto [meshId, v] = impl_->meshRow(artifactId, meshVersion);
    QSqlQuery q = c.run("SELECT p.placement, s.folder, s.scanned, s.operator, s.device, s.firmware, s.calibration "
                        "FROM provenance p LEFT JOIN scan_sessions s ON s.id = p.session_id WHERE p.mesh_id = ?",
                        {id64(meshId)}, "reading the provenance");
    if (!q.next()) return std::nullopt;
    Provenance p;
    p.placementJson = str(q.value(0));
    p.sessionFolder = str(q.value(1));
    p.sessionDate = str(q.value(2));
    p.operatorName = str(q.value(3));
    p.device = str(q.value(4));
    p.firmware = str(q.value(5));
    p.calibrationJson = str(q.value(6));
    QSqlQuery s = c.run("SELECT stage, options, figures, lithoscan_version FROM processing_stages WHERE mesh_id = ? ORDER BY seq",
                        {id64(meshId)}, "reading the processing stages");
    while (s.next()) p.stages.push_back({str(s.value(0)), str(s.value(1)), str(s.value(2)), str(s.value(3))});
    return p;
}

}  // namespace lithoscan::cat
