// XYZ, TXT and CSV point lists.
#include <gtest/gtest.h>

#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

TEST(XyzIo, ReadsSeparatorsCommentsAndBlankLines) {
    ScratchDir dir;
    writeFile(dir / "p.xyz",
              "# scan of board 3\r\n"
              "1.5 2 -3e-2\r\n"
              "\r\n"
              "\t4,\t5 , 6   // trailing comment\r\n"
              "// a whole-line comment\n"
              "+7.25,8,9,\n");
    const PointCloud c = readPointCloud(dir / "p.xyz");
    ASSERT_EQ(c.size(), 3u);
    EXPECT_EQ(c.position(0), Eigen::Vector3f(1.5f, 2.f, -3e-2f));
    EXPECT_EQ(c.position(1), Eigen::Vector3f(4, 5, 6));
    EXPECT_EQ(c.position(2), Eigen::Vector3f(7.25f, 8, 9));
    EXPECT_FALSE(c.hasNormals());
}

TEST(XyzIo, SixNumbersCarryNormals) {
    ScratchDir dir;
    writeFile(dir / "n.txt", "0 0 0 0 0 1\n1 1 1 0 1 0\n");
    const PointCloud c = readPointCloud(dir / "n.txt");
    ASSERT_TRUE(c.hasNormals());
    EXPECT_EQ(c.normal(1), Eigen::Vector3f(0, 1, 0));
}

TEST(XyzIo, AColumnHeaderLineIsAccepted) {
    ScratchDir dir;
    writeFile(dir / "h.csv", "X,Y,Z,nx,ny,nz\n1,2,3,0,0,1\n");
    const PointCloud c = readPointCloud(dir / "h.csv");
    ASSERT_EQ(c.size(), 1u);
    EXPECT_TRUE(c.hasNormals());
}

struct XyzDamage {
    const char* text;
    std::uint64_t line;
    const char* says;
};
// Readable test names in ctest: the value printed is what the case checks.
inline void PrintTo(const XyzDamage& c, std::ostream* os) { *os << c.says; }

class XyzErrors : public ::testing::TestWithParam<XyzDamage> {};

TEST_P(XyzErrors, NameTheLine) {
    ScratchDir dir;
    writeFile(dir / "bad.xyz", GetParam().text);
    const IoError e = expectIoError([&] { (void)readPointCloud(dir / "bad.xyz"); });
    ASSERT_TRUE(e.where().line.has_value()) << e.what();
    EXPECT_EQ(*e.where().line, GetParam().line) << e.what();
    EXPECT_TRUE(mentions(e, GetParam().says));
    EXPECT_TRUE(mentions(e, "bad.xyz"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, XyzErrors,
    ::testing::Values(XyzDamage{"1 2 3\n4 5\n", 2, "expected 3 numbers per line"},
                      XyzDamage{"1 2 3 4\n", 1, "found 4 values"},
                      XyzDamage{"1 2 3\n# note\n4 5 six\n", 3, "expected a number, found 'six'"},
                      XyzDamage{"1 2 3 0 0 1\n1 2 3\n", 2, "expected 6 numbers per line, as line 1 has"},
                      XyzDamage{"1,,2,3\n", 1, "empty field"},
                      XyzDamage{"1 2 nan\n", 1, "finite"},
                      XyzDamage{"1 2 1e999\n", 1, "expected a number"},
                      XyzDamage{"1 2 3 4 5 6 7 8\n", 1, "more than 6 numbers"},
                      XyzDamage{"x y\n", 1, "found 2 values"},
                      XyzDamage{"\x01\x02\x03 PK garbage\n", 1, "expected"}));

TEST(XyzIo, RoundTripsToPrintedPrecisionInEveryFlavour) {
    ScratchDir dir;
    const PointCloud cloud = sampleMesh(9).vertices.clone();
    for (const char* name : {"c.xyz", "c.txt", "c.csv"}) {
        writePointCloud(dir / name, cloud);
        const PointCloud back = readPointCloud(dir / name);
        expectSamePositions(cloud, back);  // 9 digits reproduce a float
        expectSameNormals(cloud, back);
    }
    EXPECT_NE(readFile(dir / "c.csv").find(','), std::string::npos);
    EXPECT_EQ(readFile(dir / "c.xyz").find(','), std::string::npos);
    WriteOptions o;
    o.precision = 3;
    o.writeNormals = false;
    writePointCloud(dir / "short.xyz", cloud, o);
    const PointCloud back = readPointCloud(dir / "short.xyz");
    EXPECT_FALSE(back.hasNormals());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(back.position(i)[k], cloud.position(i)[k], 5e-3f * std::max(1.f, std::abs(cloud.position(i)[k])));
        }
    }
}

TEST(XyzIo, MeshWrittenAsXyzKeepsItsVertices) {
    ScratchDir dir;
    const IndexedMesh mesh = sampleMesh(4);
    writeMesh(dir / "m.xyz", mesh);
    const IndexedMesh back = readMesh(dir / "m.xyz");
    expectSamePositions(mesh.vertices, back.vertices);
    EXPECT_TRUE(back.triangles.empty());
}

}  // namespace
}  // namespace lithoscan::test
