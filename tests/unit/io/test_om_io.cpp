// OpenMesh's OM format: labels and normals round trip through OpenMesh's own reader and
// writer, and damaged files are refused before OpenMesh can misread them.
#include <random>

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

TriMesh sampleTriMesh(int n = 8) { return toTriMesh(sampleMesh(n)); }

TEST(OmIo, FaceLabelsRoundTripThroughOpenMesh) {
    ScratchDir dir;
    const TriMesh mesh = sampleTriMesh();
    writeTriMesh(dir / "m.om", mesh);
    const TriMesh back = readTriMesh(dir / "m.om");
    ASSERT_EQ(back.n_vertices(), mesh.n_vertices());
    ASSERT_EQ(back.n_faces(), mesh.n_faces());
    std::set<std::int32_t> seen;
    for (auto f : mesh.faces()) {
        ASSERT_EQ(back.faceLabel(f), mesh.faceLabel(f)) << "face " << f.idx();
        seen.insert(back.faceLabel(f));
    }
    EXPECT_EQ(seen, (std::set<std::int32_t>{-1, 0, 7, 12}));  // the test data really varies
    for (auto v : mesh.vertices()) {
        ASSERT_EQ(back.point(v), mesh.point(v));
        ASSERT_EQ(back.normal(v), mesh.normal(v));
    }
    for (auto f : mesh.faces()) ASSERT_EQ(back.normal(f), mesh.normal(f));
    // The label property stays the one TriMesh knows, with nothing left over from reading.
    OpenMesh::FPropHandleT<std::int32_t> h;
    EXPECT_TRUE(back.get_property_handle(h, TriMesh::kFaceLabelProperty));
    if (std::string_view(TriMesh::kFaceLabelProperty) != "label") {
        EXPECT_FALSE(back.get_property_handle(h, "label"));
    }
    std::size_t faceProperties = 0;
    for (auto it = back.fprops_begin(); it != back.fprops_end(); ++it) faceProperties += (*it && (*it)->name() == "label") ? 1 : 0;
    EXPECT_EQ(faceProperties, 1u);  // one label property, not a mirror beside it
}

TEST(OmIo, WithoutLabelsTheyReadAsNone) {
    ScratchDir dir;
    WriteOptions o;
    o.writeLabels = false;
    writeTriMesh(dir / "m.om", sampleTriMesh(), o);
    const TriMesh back = readTriMesh(dir / "m.om");
    for (auto f : back.faces()) ASSERT_EQ(back.faceLabel(f), kLabelNone);
}

TEST(OmIo, DeletedElementsAreNotWritten) {
    ScratchDir dir;
    TriMesh mesh = sampleTriMesh(5);
    const auto n = mesh.n_faces();
    mesh.delete_face(mesh.face_handle(0), true);
    writeTriMesh(dir / "m.om", mesh);
    const TriMesh back = readTriMesh(dir / "m.om");
    EXPECT_EQ(back.n_faces(), n - 1);
    for (auto f : back.faces()) EXPECT_FALSE(back.status(f).deleted());
}

TEST(OmIo, IndexedMeshAndPointsGoThroughOm) {
    ScratchDir dir;
    const IndexedMesh mesh = sampleMesh(6);
    writeMesh(dir / "m.om", mesh);
    const IndexedMesh back = readMesh(dir / "m.om");
    expectSamePositions(mesh.vertices, back.vertices);
    EXPECT_EQ(back.triangles, mesh.triangles);
    EXPECT_EQ(back.faceLabels, mesh.faceLabels);
    expectSamePositions(mesh.vertices, readPointCloud(dir / "m.om"));
    writePointCloud(dir / "c.om", mesh.vertices);
    expectSamePositions(mesh.vertices, readPointCloud(dir / "c.om"));
}

TEST(OmIo, TriMeshThroughOtherFormatsKeepsLabelsWhereTheFormatCan) {
    ScratchDir dir;
    const TriMesh mesh = sampleTriMesh(6);
    writeTriMesh(dir / "m.ply", mesh);
    const TriMesh back = readTriMesh(dir / "m.ply");
    ASSERT_EQ(back.n_faces(), mesh.n_faces());
    for (auto f : mesh.faces()) ASSERT_EQ(back.faceLabel(f), mesh.faceLabel(f));
}

TEST(OmDamage, EveryTruncationIsAnIoError) {
    ScratchDir dir;
    writeTriMesh(dir / "m.om", sampleTriMesh(4));
    const std::string bytes = readFile(dir / "m.om");
    ASSERT_GT(bytes.size(), 100u);
    for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
        writeFile(dir / "cut.om", bytes.substr(0, cut));
        EXPECT_THROW((void)readTriMesh(dir / "cut.om"), IoError) << "cut at " << cut << " of " << bytes.size();
    }
}

TEST(OmDamage, CorruptedBytesNeverCrashOrLeaveBrokenConnectivity) {
    ScratchDir dir;
    writeTriMesh(dir / "m.om", sampleTriMesh(4));
    const std::string bytes = readFile(dir / "m.om");
    std::mt19937 rng(1234);
    int refused = 0;
    for (int trial = 0; trial < 1500; ++trial) {
        std::string damaged = bytes;
        for (int k = 0; k < 1 + trial % 3; ++k) damaged[rng() % damaged.size()] = static_cast<char>(rng());
        writeFile(dir / "bad.om", damaged);
        try {
            const IndexedMesh m = toIndexedMesh(readTriMesh(dir / "bad.om"));
            for (const Triangle& t : m.triangles) {
                for (std::uint32_t i : t) ASSERT_LT(i, m.vertices.size());
            }
        } catch (const IoError&) {
            ++refused;
        }
    }
    EXPECT_GT(refused, 100);  // most damage is caught; what passes is a consistent mesh
}

TEST(OmDamage, HeaderProblemsAreNamed) {
    ScratchDir dir;
    writeTriMesh(dir / "m.om", sampleTriMesh(3));
    std::string bytes = readFile(dir / "m.om");
    std::string bad = bytes;
    bad[0] = 'X';
    writeFile(dir / "magic.om", bad);
    EXPECT_TRUE(mentions(expectIoError([&] { (void)readTriMesh(dir / "magic.om"); }), "magic"));
    bad = bytes;
    bad[3] = 0x21;  // format 1.1
    writeFile(dir / "old.om", bad);
    EXPECT_TRUE(mentions(expectIoError([&] { (void)readTriMesh(dir / "old.om"); }), "not supported"));
    bad = bytes;
    bad[7] = 0x40;  // a billion vertices
    writeFile(dir / "count.om", bad);
    const IoError e = expectIoError([&] { (void)readTriMesh(dir / "count.om"); });
    EXPECT_TRUE(mentions(e, "cannot fit"));
    EXPECT_EQ(*e.where().byteOffset, 4u);
    writeFile(dir / "text.om", "this is not a mesh at all");
    EXPECT_TRUE(mentions(expectIoError([&] { (void)readTriMesh(dir / "text.om"); }), "magic"));
}

}  // namespace
}  // namespace lithoscan::test
