// The catalogue on both engines (issue 14): artifacts and metadata, meshes with versions,
// clouds and provenance, annotation sets with versions, history, schema checks, and bad input
// that must change nothing.
#include <algorithm>
#include <fstream>

#include "catalogue/database.h"
#include "catalogue/schema.h"
#include "catalogue_fixture.h"
#include "io/om_bytes.h"
#include "mesh/mesh_stats.h"

namespace lithoscan::test {
namespace {

using namespace lithoscan::cat;

ArtifactMetadata find(const std::string& inventory, const std::string& site = "Abri Test", const std::string& material = "flint") {
    ArtifactMetadata m;
    m.inventory = inventory;
    m.collection = "2026";
    m.site = site;
    m.material = material;
    m.typology = "handaxe";
    m.fields["weight_g"] = "112.5";
    return m;
}

TEST_P(CatalogueTest, CreatesAndReopensWithItsSchemaVersion) {
    {
        Catalogue c = create();
        const CatalogueInfo i = c.info();
        EXPECT_EQ(i.engine, postgres() ? "PostgreSQL" : "SQLite");
        EXPECT_EQ(i.schemaVersion, Catalogue::currentSchemaVersion());
        EXPECT_EQ(i.artifacts, 0u);
    }
    EXPECT_THROW(create(), CatalogueError);  // an existing catalogue is never overwritten
    Catalogue again = open();
    EXPECT_EQ(again.info().schemaVersion, Catalogue::currentSchemaVersion());
}

TEST_P(CatalogueTest, AddsListsAndFiltersArtifacts) {
    Catalogue c = create();
    c.addArtifact(find("LS-1", "Abri Test", "flint"));
    c.addArtifact(find("LS-2", "Abri Test", "quartzite"));
    c.addArtifact(find("LS-3", "Grotte Nord", "flint"));
    ArtifactMetadata other = find("LS-1");
    other.collection = "2025";  // the same number in another collection is another artifact
    c.addArtifact(other);

    EXPECT_EQ(c.list().size(), 4u);
    const auto flintAtAbri = c.list({{"site", "Abri Test"}, {"material", "flint"}});
    ASSERT_EQ(flintAtAbri.size(), 2u);
    EXPECT_EQ(flintAtAbri[0].meta.inventory, "LS-1");
    EXPECT_EQ(c.list({{"site", "nord", true}}).size(), 1u);  // contains, any case
    EXPECT_EQ(c.list({{"weight_g", "112.5"}, {"collection", "2026"}}).size(), 3u);
    EXPECT_EQ(c.list({{"site", "100%", true}}).size(), 0u);  // LIKE's wildcards are literal

    const ArtifactRow row = c.artifact("LS-3", "2026");
    EXPECT_EQ(row.meta.site, "Grotte Nord");
    EXPECT_EQ(row.meta.fields.at("weight_g"), "112.5");
    EXPECT_EQ(row.rowVersion, 1);
    EXPECT_FALSE(row.currentMesh);
    EXPECT_THROW(c.artifact("LS-1"), InvalidArgument);  // in two collections: which one?
    EXPECT_THROW(c.artifact("LS-404"), NotFound);
}

TEST_P(CatalogueTest, DuplicateInventoryNumberChangesNothing) {
    Catalogue c = create();
    c.addArtifact(find("LS-1"));
    ArtifactMetadata dup = find("LS-1", "Elsewhere");
    EXPECT_THROW(c.addArtifact(dup), Conflict);
    EXPECT_EQ(c.list().size(), 1u);
    EXPECT_EQ(c.artifact("LS-1").meta.site, "Abri Test");
    EXPECT_THROW(c.addArtifact(ArtifactMetadata{}), InvalidArgument);
}

TEST_P(CatalogueTest, EditsBumpTheRowVersionAndStaleEditsAreRefused) {
    Catalogue c = create();
    const auto id = c.addArtifact(find("LS-1"));
    EXPECT_EQ(c.editArtifact(id, {{"site", "Abri Neuf"}, {"weight_g", "110"}, {"colour", "grey"}}, 1), 2);
    EXPECT_THROW(c.editArtifact(id, {{"site", "Stale"}}, 1), Conflict);
    const ArtifactRow row = c.artifactById(id);
    EXPECT_EQ(row.meta.site, "Abri Neuf");
    EXPECT_EQ(row.meta.fields.at("colour"), "grey");
    EXPECT_EQ(row.rowVersion, 2);
    // Removing a free field, renumbering.
    c.editArtifact(id, {{"colour", ""}, {"inventory", "LS-1a"}});
    EXPECT_EQ(c.artifact("LS-1a").meta.fields.count("colour"), 0u);

    const auto h = c.history(id);
    ASSERT_GE(h.size(), 5u);
    EXPECT_EQ(h[0].action, "created");
    EXPECT_EQ(h[1].field, "site");
    EXPECT_EQ(h[1].oldValue, "Abri Test");
    EXPECT_EQ(h[1].newValue, "Abri Neuf");
    EXPECT_EQ(h[1].who, "tester");
}

TEST_P(CatalogueTest, AMeshComesBackExactlyWithItsLabelsAndFigures) {
    Catalogue c = create();
    const auto id = c.addArtifact(find("LS-1"));
    const IndexedMesh tool = labelledTool();
    const TriMesh tri = toTriMesh(tool);
    const MeshInfo info = c.storeMesh(id, tri, "test");
    EXPECT_EQ(info.version, 1);
    EXPECT_EQ(info.faces, tool.triangles.size());
    const MeshStats stats = computeMeshStats(tool);
    EXPECT_NEAR(info.area, stats.area, 1e-6 * stats.area);
    ASSERT_TRUE(info.volume && stats.volume);
    EXPECT_NEAR(*info.volume, *stats.volume, 1e-6 * *stats.volume);

    const IndexedMesh back = toIndexedMesh(c.loadMesh(id));
    ASSERT_EQ(back.triangles, tool.triangles);
    ASSERT_EQ(back.faceLabels, tool.faceLabels);
    EXPECT_EQ(back.vertices.xs(), tool.vertices.xs());
    EXPECT_EQ(back.vertices.zs(), tool.vertices.zs());

    // Reprocessing keeps the earlier version and makes the new one current.
    const IndexedMesh second = labelledTool(4);
    c.storeMesh(id, toTriMesh(second), "test again");
    const auto versions = c.meshVersions(id);
    ASSERT_EQ(versions.size(), 2u);
    EXPECT_FALSE(versions[0].current);
    EXPECT_TRUE(versions[1].current);
    EXPECT_EQ(c.artifactById(id).currentMesh->version, 2);
    EXPECT_EQ(toIndexedMesh(c.loadMesh(id, 1)).triangles, tool.triangles);
    c.setCurrentMesh(id, 1);
    EXPECT_EQ(c.artifactById(id).currentMesh->version, 1);
    EXPECT_THROW(c.loadMesh(id, 7), NotFound);
    EXPECT_TRUE(c.check().ok());
}

TEST_P(CatalogueTest, CloudAndProvenanceAreKeptWithTheMeshVersion) {
    Catalogue c = create();
    const auto id = c.addArtifact(find("LS-1"));
    c.storeMesh(id, toTriMesh(labelledTool()), "pipeline");
    PointCloud cloud;
    for (int i = 0; i < 1000; ++i) cloud.addPoint({float(i) * 0.1f, float(i % 7), -float(i) / 3.0f});
    cloud.enableHeads();
    for (std::size_t i = 0; i < cloud.size(); ++i) cloud.setHead(i, headFromIndex(int(i % 4)));
    const CloudInfo ci = c.storeCloud(id, cloud);
    EXPECT_EQ(ci.pointsPerHead[0], 250u);
    const PointCloud back = c.loadCloud(id);
    EXPECT_EQ(back.xs(), cloud.xs());
    EXPECT_EQ(back.zs(), cloud.zs());
    EXPECT_EQ(back.heads(), cloud.heads());

    Provenance p;
    p.sessionFolder = "/data/sessions/board-7";
    p.sessionDate = "2026-12-20T09:00:00Z";
    p.operatorName = "curator";
    p.device = "LSHUB-SIM-0001";
    p.firmware = "sim 1.0.0";
    p.placementJson = R"({"group": 7})";
    p.stages = {{"merging", R"({"key_set": "A"})", R"({"points_before": 240478, "points_after": 160801})", "0.1.0"},
                {"reconstruction", "{}", R"({"triangles": 321000})", ""}};
    c.storeProvenance(id, p);
    const auto q = c.provenance(id);
    ASSERT_TRUE(q);
    EXPECT_EQ(q->device, "LSHUB-SIM-0001");
    ASSERT_EQ(q->stages.size(), 2u);
    EXPECT_EQ(q->stages[0].figuresJson, p.stages[0].figuresJson);
    EXPECT_FALSE(q->stages[1].version.empty());  // the running Lithoscan's version when not given
    EXPECT_EQ(c.info().sessions, 1u);
}

TEST_P(CatalogueTest, AnnotationSetsAreVersionedComparedAndRestored) {
    Catalogue c = create();
    const auto id = c.addArtifact(find("LS-1"));
    const IndexedMesh tool = labelledTool();
    c.storeMesh(id, toTriMesh(tool), "test");

    AnnotationSet set;
    set.faceLabels = tool.faceLabels;
    set.legend = defaultLegend(tool.faceLabels);
    const auto v1 = c.saveAnnotations(id, set, "first pass");
    EXPECT_EQ(v1.version, 1);

    AnnotationSet edited = set;
    std::size_t changed = 0;
    for (std::size_t f = 0; f < edited.faceLabels.size(); f += 10, ++changed) edited.faceLabels[f] = 99;
    edited.legend.push_back({99, LabelClass::Retouch, 0, 0, 0xd62728, "retouch"});
    EXPECT_EQ(c.saveAnnotations(id, edited, "retouch", 1).version, 2);
    EXPECT_THROW(c.saveAnnotations(id, edited, "stale", 1), Conflict);

    std::size_t really = 0;
    for (std::size_t f = 0; f < tool.faceLabels.size(); ++f) really += tool.faceLabels[f] != edited.faceLabels[f];
    const AnnotationDiff d = c.compareAnnotations(id, "scars", 1, 2);
    EXPECT_EQ(d.changedFaces, really);
    const auto gained99 = std::find_if(d.changes.begin(), d.changes.end(), [](auto& ch) { return ch.label == 99; });
    ASSERT_NE(gained99, d.changes.end());
    EXPECT_EQ(gained99->gained, really);

    EXPECT_EQ(c.restoreAnnotations(id, "scars", 1).version, 3);
    const AnnotationSet back = c.loadAnnotations(id, "scars");
    EXPECT_EQ(back.faceLabels, tool.faceLabels);
    EXPECT_EQ(back.legend.size(), set.legend.size());
    EXPECT_EQ(c.loadAnnotations(id, "scars", 2).legend.back().cls, LabelClass::Retouch);
    EXPECT_EQ(c.annotationVersions(id, "scars").size(), 3u);

    // A label count that is not the mesh's face count is refused and saves nothing.
    AnnotationSet wrong = set;
    wrong.faceLabels.pop_back();
    EXPECT_THROW(c.saveAnnotations(id, wrong), InvalidArgument);
    EXPECT_EQ(c.annotationVersions(id, "scars").size(), 3u);
    EXPECT_THROW(c.loadAnnotations(id, "ridges"), NotFound);
}

TEST_P(CatalogueTest, ATransactionThatFailsLeavesNothingBehind) {
    Catalogue c = create();
    EXPECT_THROW(c.transaction([&] {
        const auto id = c.addArtifact(find("LS-1"));
        c.storeMesh(id, toTriMesh(labelledTool()), "test");
        c.addArtifact(find("LS-1"));  // duplicate: the whole transaction goes
    }),
                 Conflict);
    EXPECT_EQ(c.info().artifacts, 0u);
    EXPECT_EQ(c.info().meshes, 0u);
    c.addArtifact(find("LS-2"));  // and the catalogue is usable afterwards
    EXPECT_EQ(c.info().artifacts, 1u);
}

TEST_P(CatalogueTest, ADamagedMeshIsReportedByLoadAndCheck) {
    {
        Catalogue c = create();
        const auto id = c.addArtifact(find("LS-1"));
        c.storeMesh(id, toTriMesh(labelledTool()), "test");
        EXPECT_TRUE(c.check().ok());
    }
    // Cut the blob in half, as a disk fault or a foreign tool might.
    rawExec(postgres() ? "UPDATE mesh_blobs SET om = substring(om from 1 for 4000)" : "UPDATE mesh_blobs SET om = substr(om, 1, 4000)");
    rawExec("UPDATE meshes SET om_bytes = 4000");
    Catalogue c = open();
    const auto id = *c.findArtifact("LS-1");
    try {
        c.loadMesh(id);
        FAIL() << "a damaged mesh loaded";
    } catch (const CatalogueError& e) {
        EXPECT_NE(std::string(e.what()).find("LS-1"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("damaged"), std::string::npos) << e.what();
    }
    const CheckReport r = c.check();
    ASSERT_EQ(r.problems.size(), 1u);
    EXPECT_NE(r.problems[0].find("mesh version 1 of LS-1"), std::string::npos) << r.problems[0];
    EXPECT_EQ(c.artifactById(id).meta.site, "Abri Test");  // the rest is readable
}

TEST_P(CatalogueTest, ACatalogueOfANewerLithoscanIsRefused) {
    create();
    rawExec("UPDATE catalogue_info SET value = '99' WHERE key = 'schema_version'");
    try {
        open();
        FAIL() << "opened a newer catalogue";
    } catch (const SchemaError& e) {
        EXPECT_NE(std::string(e.what()).find("newer Lithoscan"), std::string::npos) << e.what();
    }
}

TEST_P(CatalogueTest, ADatabaseWithoutACatalogueIsRefused) {
    rawExec("CREATE TABLE finds (id INTEGER)");  // a database that another program made
    try {
        open();
        FAIL() << "opened a database that holds no catalogue";
    } catch (const SchemaError& e) {
        EXPECT_NE(std::string(e.what()).find("not a Lithoscan catalogue"), std::string::npos) << e.what();
    }
}

TEST_P(CatalogueTest, EveryEarlierSchemaVersionUpgradesInPlace) {
    for (int v = 1; v <= Catalogue::currentSchemaVersion(); ++v) {
        SCOPED_TRACE("from schema version " + std::to_string(v));
        ScratchDir d;
        std::optional<FreshPostgresDatabase> pg;
        const std::string where = postgres() ? (pg.emplace(), pg->url()) : (d / "old.lithocat").string();
        {
            cat::OpenOptions o;
            db::Connection conn(db::parseLocation(where), o, postgres());
            schema::createAtVersion(conn, v, "test");
            // What every version since 1 has: a collection and an artifact.
            conn.run("INSERT INTO collections (name) VALUES ('old')", {}, "test");
            conn.run("INSERT INTO artifacts (collection_id, inventory, site, created, modified, modified_by) "
                     "VALUES ((SELECT id FROM collections WHERE name = 'old'), 'OLD-1', 'Site', 'then', 'then', 'someone')",
                     {}, "test");
        }
        Catalogue c = Catalogue::open(where);
        EXPECT_EQ(c.info().schemaVersion, Catalogue::currentSchemaVersion());
        EXPECT_EQ(c.artifact("OLD-1").meta.site, "Site");
        EXPECT_TRUE(c.check().ok());
    }
}

// Schema version 2: PostgreSQL stores the blobs uncompressed out of line (STORAGE EXTERNAL); a
// version-1 catalogue is upgraded in place and then stores and loads meshes as before.
TEST_P(CatalogueTest, AVersion1CatalogueUpgradesToUncompressedBlobStorage) {
    ScratchDir d;
    std::optional<FreshPostgresDatabase> pg;
    const std::string where = postgres() ? (pg.emplace(), pg->url()) : (d / "v1.lithocat").string();
    const TriMesh mesh = toTriMesh(labelledTool());
    {
        cat::OpenOptions o;
        db::Connection conn(db::parseLocation(where), o, postgres());
        schema::createAtVersion(conn, 1, "test");
        conn.run("INSERT INTO collections (name) VALUES ('old')", {}, "test");
    }
    {
        Catalogue c = Catalogue::open(where);  // upgrades it (SQLite has nothing to change in version 2)
        EXPECT_EQ(c.info().schemaVersion, Catalogue::currentSchemaVersion());
    }
    auto storage = [&](const char* table, const char* column) {
        cat::OpenOptions o;
        db::Connection conn(db::parseLocation(where), o, true);
        return db::str(conn.scalar(std::string("SELECT attstorage FROM pg_attribute WHERE attrelid = '") + table +
                                       "'::regclass AND attname = '" + column + "'",
                                   {}, "test"));
    };
    if (postgres()) {
        EXPECT_EQ(storage("mesh_blobs", "om"), "e");
        EXPECT_EQ(storage("annotation_versions", "labels"), "e");
        EXPECT_EQ(storage("clouds", "data"), "e");
    }
    Catalogue c = Catalogue::open(where);
    const auto id = c.addArtifact(find("UP-1"));
    c.storeMesh(id, mesh, "test");
    const TriMesh back = c.loadMesh(id);
    ASSERT_EQ(back.n_faces(), mesh.n_faces());
    for (auto f : mesh.faces()) ASSERT_EQ(back.faceLabel(f), mesh.faceLabel(f));
    EXPECT_TRUE(c.check().ok());
}

// Schema version 3: the OM blobs move from the meshes rows into mesh_blobs. A version-2
// catalogue with two versions of a mesh, written as version 2 wrote them, keeps both exactly.
TEST_P(CatalogueTest, AVersion2CatalogueMovesItsMeshBlobsIntoTheirOwnTable) {
    ScratchDir d;
    std::optional<FreshPostgresDatabase> pg;
    const std::string where = postgres() ? (pg.emplace(), pg->url()) : (d / "v2.lithocat").string();
    const TriMesh first = toTriMesh(labelledTool());
    TriMesh second = first;
    for (auto f : second.faces()) second.setFaceLabel(f, 7);
    {
        cat::OpenOptions o;
        db::Connection conn(db::parseLocation(where), o, postgres());
        schema::createAtVersion(conn, 2, "test");
        conn.run("INSERT INTO collections (name) VALUES ('old')", {}, "test");
        conn.run("INSERT INTO artifacts (collection_id, inventory, created, modified, modified_by) "
                 "VALUES ((SELECT id FROM collections WHERE name = 'old'), 'V2-1', 'then', 'then', 'someone')",
                 {}, "test");
        int version = 0;
        for (const TriMesh* mesh : std::initializer_list<const TriMesh*>{&first, &second}) {
            ++version;
            const std::string om = io::writeOmBytes(*mesh);
            conn.run("INSERT INTO meshes (artifact_id, version, is_current, vertices, faces, min_x, min_y, min_z, max_x, max_y, "
                     "max_z, area, source, created, author, om_bytes, om) VALUES ((SELECT id FROM artifacts), ?, ?, ?, ?, 0, 0, 0, "
                     "1, 1, 1, 1, 'v2', 'then', 'someone', ?, ?)",
                     {version, version == 2 ? 1 : 0, QVariant::fromValue<qlonglong>(mesh->n_vertices()),
                      QVariant::fromValue<qlonglong>(mesh->n_faces()), QVariant::fromValue<qlonglong>(om.size()),
                      QByteArray(om.data(), static_cast<qsizetype>(om.size()))},
                     "test");
        }
    }
    Catalogue c = Catalogue::open(where);
    EXPECT_EQ(c.info().schemaVersion, 3);
    EXPECT_TRUE(c.check().ok());
    const auto id = *c.findArtifact("V2-1");
    for (int version : {1, 2}) {
        SCOPED_TRACE("mesh version " + std::to_string(version));
        const TriMesh& want = version == 1 ? first : second;
        const TriMesh back = c.loadMesh(id, version);
        ASSERT_EQ(back.n_faces(), want.n_faces());
        ASSERT_EQ(back.n_vertices(), want.n_vertices());
        for (auto f : want.faces()) ASSERT_EQ(back.faceLabel(f), want.faceLabel(f));
        for (auto v : want.vertices()) ASSERT_EQ(back.point(v), want.point(v));
    }
    EXPECT_EQ(c.loadMesh(id).faceLabel(*second.faces().begin()), 7);  // the current one
    c.storeMesh(id, first, "after the upgrade");
    EXPECT_EQ(c.meshVersions(id).size(), 3u);
    EXPECT_TRUE(c.check().ok());
}

TEST_P(CatalogueTest, AReadOnlyCatalogueReadsAndRefusesWrites) {
    {
        Catalogue c = create();
        c.addArtifact(find("LS-1"));
    }
    OpenOptions ro;
    ro.readOnly = true;
    Catalogue c = open(ro);
    EXPECT_EQ(c.list().size(), 1u);
    try {
        c.addArtifact(find("LS-2"));
        FAIL() << "wrote to a read-only catalogue";
    } catch (const DatabaseError& e) {
        EXPECT_NE(std::string(e.what()).find("read-only"), std::string::npos) << e.what();
    }
    EXPECT_EQ(c.list().size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(Engines, CatalogueTest, ::testing::Values(Engine::Sqlite, Engine::Postgres), engineName);

// ---- what only one engine has -------------------------------------------------------------

TEST(CatalogueSqlite, AFileThatIsNotACatalogueIsRefused) {
    ScratchDir d;
    {
        std::ofstream f(d / "notes.lithocat");
        f << "these are my notes, not a catalogue\n";
    }
    try {
        Catalogue::open((d / "notes.lithocat").string());
        FAIL();
    } catch (const DatabaseError& e) {
        EXPECT_NE(std::string(e.what()).find("not a Lithoscan catalogue"), std::string::npos) << e.what();
    }
    EXPECT_THROW(Catalogue::open((d / "missing.lithocat").string()), DatabaseError);
    EXPECT_THROW(Catalogue::create((d / "no-such-folder" / "x.lithocat").string()), DatabaseError);
}

TEST(CataloguePostgres, AServerThatIsDownIsNamed) {
    try {
        Catalogue::open(unreachableServerUrl());
        FAIL();
    } catch (const DatabaseError& e) {
        EXPECT_NE(std::string(e.what()).find("server"), std::string::npos) << e.what();
    }
}

TEST(CataloguePostgres, AWrongPasswordIsNamed) {
    try {
        Catalogue::open(passwordServerUrl("lithoscan_pw", "not-the-password"));
        FAIL();
    } catch (const DatabaseError& e) {
        EXPECT_NE(std::string(e.what()).find("password"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace lithoscan::test

namespace lithoscan::test {
namespace {

// A full disk, for real: a 1.5 MB tmpfs (root may mount one, as the tests run in CI).
class SmallDisk {
public:
    SmallDisk() {
        std::filesystem::create_directories(dir_.path() / "disk");
        const std::string cmd = "mount -t tmpfs -o size=1536k tmpfs '" + (dir_.path() / "disk").string() + "' 2>/dev/null";
        mounted_ = std::system(cmd.c_str()) == 0;
    }
    ~SmallDisk() {
        if (mounted_) std::system(("umount '" + (dir_.path() / "disk").string() + "'").c_str());
    }
    bool mounted() const { return mounted_; }
    std::filesystem::path path() const { return dir_.path() / "disk"; }

private:
    ScratchDir dir_;
    bool mounted_ = false;
};

TEST(CatalogueSqlite, AFullDiskIsNamedAndLosesNothingSaved) {
    SmallDisk disk;
    if (!disk.mounted()) GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): the full-disk case is not tested";
    const std::string where = (disk.path() / "full.lithocat").string();
    {
        Catalogue c = Catalogue::create(where);
        ArtifactMetadata m;
        m.inventory = "LS-1";
        m.site = "kept";
        c.addArtifact(m);
    }
    Catalogue c = Catalogue::open(where);
    const auto id = *c.findArtifact("LS-1");
    // A mesh far larger than the disk: its OM blob does not fit.
    synth::ToolOptions o;
    o.type = synth::ToolType::Handaxe;
    o.seed = 3;
    o.targetEdge = 0.4;
    const TriMesh big = toTriMesh(synth::makeStoneTool(o).mesh);
    ASSERT_GT(big.n_faces() * 52, 3u << 20);  // OM takes about 52 bytes a face: twice the disk
    try {
        c.storeMesh(id, big, "too big");
        FAIL() << "a mesh larger than the disk was stored";
    } catch (const DatabaseError& e) {
        const std::string what = e.what();
        EXPECT_TRUE(what.find("disk is full") != std::string::npos || what.find("I/O error") != std::string::npos) << what;
        EXPECT_NE(what.find("nothing of this change was saved"), std::string::npos) << what;
    }
    // What was saved before is all there, and the catalogue is sound.
    Catalogue again = Catalogue::open(where);
    EXPECT_EQ(again.artifact("LS-1").meta.site, "kept");
    EXPECT_TRUE(again.meshVersions(id).empty());
    EXPECT_TRUE(again.check().ok());
}

// The write-ahead log is copied into the file by a thread of its own after each commit
// (wal_checkpointer.h): the log starts over instead of growing with every save, what was
// saved is read back by another connection, and once the catalogue closes the file alone
// holds everything (no log is left beside it).
TEST(CatalogueSqlite, TheLogIsCheckpointedInTheBackgroundAndNeverGrowsWithEachSave) {
    ScratchDir d;
    const std::string where = (d / "wal.lithocat").string();
    const std::filesystem::path wal = where + "-wal";
    constexpr int kSaves = 6;
    const QByteArray blob(1 << 20, 'x');  // 1 MB a save
    {
        db::Connection c(db::parseLocation(where), OpenOptions{}, false);
        c.execDirect("CREATE TABLE t (b BLOB)", "test");
        std::uintmax_t largest = 0;
        for (int i = 0; i < kSaves; ++i) {
            c.begin("test");
            c.run("INSERT INTO t VALUES (?)", {blob}, "test");
            c.commit("test");
            c.drainCheckpoints();
            largest = std::max(largest, std::filesystem::file_size(wal));
        }
        // One save's pages (and a little), not six saves' worth: each checkpoint let the log restart.
        EXPECT_LT(largest, std::uintmax_t{2} * static_cast<std::uintmax_t>(blob.size())) << "the log grew to " << largest << " bytes";
        db::Connection other(db::parseLocation(where), OpenOptions{}, true);
        EXPECT_EQ(other.scalar("SELECT COUNT(*) FROM t", {}, "test").toInt(), kSaves);
    }
    EXPECT_TRUE(!std::filesystem::exists(wal) || std::filesystem::file_size(wal) == 0);
    db::Connection reopened(db::parseLocation(where), OpenOptions{}, true);
    EXPECT_EQ(reopened.scalar("SELECT SUM(LENGTH(b)) FROM t", {}, "test").toLongLong(), qint64{kSaves} * blob.size());
}

}  // namespace
}  // namespace lithoscan::test
