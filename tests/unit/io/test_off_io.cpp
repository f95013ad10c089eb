// OFF meshes (Geomview): variants, polygons, round trips and damage.
#include <gtest/gtest.h>

#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

TEST(OffIo, ReadsPolygonsCommentsAndCountsOnTheKeywordLine) {
    ScratchDir dir;
    writeFile(dir / "q.off",
              "OFF 5 2 0\n# a square and a triangle\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n\n2 2 2\n4 0 1 2 3\n3 1 4 2 255 0 0\n");
    const IndexedMesh m = readMesh(dir / "q.off");
    ASSERT_EQ(m.vertices.size(), 5u);
    ASSERT_EQ(m.triangles.size(), 3u);
    EXPECT_EQ(m.triangles[0], (Triangle{0, 1, 2}));
    EXPECT_EQ(m.triangles[1], (Triangle{0, 2, 3}));
    EXPECT_EQ(m.triangles[2], (Triangle{1, 4, 2}));
    EXPECT_FALSE(m.hasFaceLabels());
}

TEST(OffIo, ReadsNormalsAndColoursOfTheVariants) {
    ScratchDir dir;
    writeFile(dir / "c.off", "CNOFF\n3 1 0\n0 0 0 0 0 1 255 0 0 255\n1 0 0 0 0 1 0.5 1.0 0 1\n0 1 0 0 0 1 0 0 255\n3 0 1 2\n");
    const IndexedMesh m = readMesh(dir / "c.off");
    ASSERT_TRUE(m.vertices.hasNormals());
    ASSERT_TRUE(m.vertices.hasColors());
    EXPECT_EQ(m.vertices.normal(2), Eigen::Vector3f(0, 0, 1));
    EXPECT_EQ(m.vertices.colors()[0], (Rgb{255, 0, 0}));
    EXPECT_EQ(m.vertices.colors()[1], (Rgb{128, 255, 0}));
    EXPECT_EQ(m.vertices.colors()[2], (Rgb{0, 0, 255}));
    writeFile(dir / "st.off", "STOFF\n3 1 0\n0 0 0 0.1 0.2\n1 0 0 0.3 0.4\n0 1 0 0.5 0.6\n3 0 1 2\n");
    EXPECT_EQ(readMesh(dir / "st.off").triangles.size(), 1u);
}

TEST(OffIo, RoundTripsPositionsNormalsColoursAndTriangles) {
    ScratchDir dir;
    const IndexedMesh mesh = sampleMesh(7);
    writeMesh(dir / "m.off", mesh);
    const IndexedMesh back = readMesh(dir / "m.off");
    expectSamePositions(mesh.vertices, back.vertices);
    expectSameNormals(mesh.vertices, back.vertices);
    EXPECT_EQ(back.vertices.colors(), mesh.vertices.colors());
    EXPECT_EQ(back.triangles, mesh.triangles);
    EXPECT_EQ(readFile(dir / "m.off").substr(0, 6), "CNOFF\n");
}

struct OffDamage {
    const char* text;
    std::uint64_t line;
    const char* says;
};
// Readable test names in ctest: the value printed is what the case checks.
inline void PrintTo(const OffDamage& c, std::ostream* os) { *os << c.says; }

class OffErrors : public ::testing::TestWithParam<OffDamage> {};

TEST_P(OffErrors, NameTheLine) {
    ScratchDir dir;
    writeFile(dir / "bad.off", GetParam().text);
    const IoError e = expectIoError([&] { (void)readMesh(dir / "bad.off"); });
    ASSERT_TRUE(e.where().line.has_value()) << e.what();
    EXPECT_EQ(*e.where().line, GetParam().line) << e.what();
    EXPECT_TRUE(mentions(e, GetParam().says));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, OffErrors,
    ::testing::Values(OffDamage{"", 1, "empty"},
                      OffDamage{"PLY\n3 1 0\n", 1, "expected an OFF keyword"},
                      OffDamage{"4OFF\n", 1, "not supported"},
                      OffDamage{"OFF BINARY\n", 1, "binary OFF is not supported"},
                      OffDamage{"OFF\nthree 1 0\n", 2, "number of vertices"},
                      OffDamage{"OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", 4, "vertex 1: expected 3 numbers, found 2"},
                      OffDamage{"OFF\n3 1 0\n0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n", 4, "expected a number, found 'x'"},
                      OffDamage{"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", 6, "face 0 refers to vertex 3"},
                      OffDamage{"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", 6, "refers to vertex -1"},
                      OffDamage{"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", 6, "expected 3 vertex indices, found 2"},
                      OffDamage{"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", 6, "at least 3"},
                      OffDamage{"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 0 1\n", 6, "2 values after the vertex indices"},
                      OffDamage{"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 7, "ends before face 1 of 2"},
                      OffDamage{"OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 6, "expected 3 numbers, found 4"},
                      OffDamage{"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", 7, "counts too small"},
                      OffDamage{"OFF\n90000000 1 0\n0 0 0\n", 2, "cannot fit"}));

}  // namespace
}  // namespace lithoscan::test
