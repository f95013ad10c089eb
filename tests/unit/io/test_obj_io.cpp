// Wavefront OBJ: corner forms, negative indices, polygons, ignored statements, damage.
#include <gtest/gtest.h>

#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

TEST(ObjIo, ReadsEveryCornerFormAndNegativeIndices) {
    ScratchDir dir;
    writeFile(dir / "m.obj",
              "# exported\nmtllib stone.mtl\no chopper\ng part1\ns 1\nusemtl flint\n"
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
              "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\nvn 0 0 -1\n"
              "f 1 2 3\n"
              "f 1/1 3/3 4/2\n"
              "f 1//1 2//1 4//2\n"
              "f -4/1/1 -3/2/1 -1/3/1\n"
              "l 1 2\n");
    const IndexedMesh m = readMesh(dir / "m.obj");
    ASSERT_EQ(m.vertices.size(), 4u);
    ASSERT_EQ(m.triangles.size(), 4u);
    EXPECT_EQ(m.triangles[1], (Triangle{0, 2, 3}));
    EXPECT_EQ(m.triangles[2], (Triangle{0, 1, 3}));
    EXPECT_EQ(m.triangles[3], (Triangle{0, 1, 3}));
    ASSERT_TRUE(m.vertices.hasNormals());
    EXPECT_EQ(m.vertices.normal(0), Eigen::Vector3f(0, 0, 1));   // the last corner naming it wins
    EXPECT_EQ(m.vertices.normal(3), Eigen::Vector3f(0, 0, 1));
    EXPECT_EQ(m.vertices.normal(2), Eigen::Vector3f(0, 0, 0));   // no corner gave it one
}

TEST(ObjIo, FansPolygonsAndReadsVertexColours) {
    ScratchDir dir;
    writeFile(dir / "p.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 0.5 0.5 0.5\nv 0.5 2 0 1 1 1\nf 1 2 3 5 4\n");
    const IndexedMesh m = readMesh(dir / "p.obj");
    ASSERT_EQ(m.triangles.size(), 3u);
    EXPECT_EQ(m.triangles[2], (Triangle{0, 4, 3}));
    ASSERT_TRUE(m.vertices.hasColors());
    EXPECT_EQ(m.vertices.colors()[3], (Rgb{128, 128, 128}));
}

TEST(ObjIo, ForwardReferencesAreAllowed) {
    ScratchDir dir;
    writeFile(dir / "f.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
    EXPECT_EQ(readMesh(dir / "f.obj").triangles.size(), 1u);
}

TEST(ObjIo, RoundTripsPositionsNormalsColoursAndTriangles) {
    ScratchDir dir;
    const IndexedMesh mesh = sampleMesh(6);
    writeMesh(dir / "m.obj", mesh);
    const IndexedMesh back = readMesh(dir / "m.obj");
    expectSamePositions(mesh.vertices, back.vertices);
    expectSameNormals(mesh.vertices, back.vertices);
    EXPECT_EQ(back.vertices.colors(), mesh.vertices.colors());
    EXPECT_EQ(back.triangles, mesh.triangles);
    // A cloud written as OBJ pairs v and vn by index.
    writePointCloud(dir / "c.obj", mesh.vertices);
    const PointCloud cloud = readPointCloud(dir / "c.obj");
    expectSameNormals(mesh.vertices, cloud);
}

struct ObjDamage {
    const char* text;
    std::uint64_t line;
    const char* says;
};
// Readable test names in ctest: the value printed is what the case checks.
inline void PrintTo(const ObjDamage& c, std::ostream* os) { *os << c.says; }

class ObjErrors : public ::testing::TestWithParam<ObjDamage> {};

TEST_P(ObjErrors, NameTheLine) {
    ScratchDir dir;
    writeFile(dir / "bad.obj", GetParam().text);
    const IoError e = expectIoError([&] { (void)readMesh(dir / "bad.obj"); });
    ASSERT_TRUE(e.where().line.has_value()) << e.what();
    EXPECT_EQ(*e.where().line, GetParam().line) << e.what();
    EXPECT_TRUE(mentions(e, GetParam().says));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ObjErrors,
    ::testing::Values(ObjDamage{"v 0 0 0\nv 1 0\n", 2, "expected 'v x y z'"},
                      ObjDamage{"v 0 0 0\nv 1 0 z\n", 2, "expected a number, found 'z'"},
                      ObjDamage{"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\nv 1 1 1\nf 1 2 6\n", 6, "refers to vertex 6"},
                      ObjDamage{"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", 4, "index 0"},
                      ObjDamage{"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", 4, "reaches before the first vertex"},
                      ObjDamage{"v 0 0 0\nv 1 0 0\nf 1 2\n", 3, "a face with 2 vertices"},
                      ObjDamage{"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n", 4, "refers to normal 1"},
                      ObjDamage{"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n", 4, "expected a corner"},
                      ObjDamage{"v 0 0 0\nv 1 0 0\nv 0 1 0\nf a b c\n", 4, "expected a vertex index"},
                      ObjDamage{"v 0 0 0\nvn 0 1\n", 2, "expected 'vn nx ny nz'"},
                      ObjDamage{"\x7f" "ELF\x02\x01\x01\n", 1, "unknown OBJ statement"}));

}  // namespace
}  // namespace lithoscan::test
