// STL: binary and ascii, the robust detection between them, vertex merging, damage.
#include <bit>
#include <cstring>

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

std::string binaryStl(const std::string& header80, const std::vector<std::array<float, 9>>& triangles) {
    std::string s = header80;
    s.resize(80, ' ');
    const auto n = static_cast<std::uint32_t>(triangles.size());
    s.append(reinterpret_cast<const char*>(&n), 4);  // the test host is little endian
    for (const auto& t : triangles) {
        const float normal[3] = {0, 0, 1};
        s.append(reinterpret_cast<const char*>(normal), 12);
        s.append(reinterpret_cast<const char*>(t.data()), 36);
        s.append(2, '\0');
    }
    return s;
}

const std::vector<std::array<float, 9>> kSquare = {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, -0.f}};

TEST(StlIo, BinaryStartingWithSolidIsStillBinaryAndCornersAreMerged) {
    static_assert(std::endian::native == std::endian::little);
    ScratchDir dir;
    writeFile(dir / "s.stl", binaryStl("solid exported by a CAD program", kSquare));
    const IndexedMesh m = readMesh(dir / "s.stl");
    ASSERT_EQ(m.vertices.size(), 4u);  // six corners, four positions (-0 and +0 are one)
    ASSERT_EQ(m.triangles.size(), 2u);
    EXPECT_EQ(m.triangles[0], (Triangle{0, 1, 2}));
    EXPECT_EQ(m.triangles[1], (Triangle{0, 2, 3}));
    EXPECT_EQ(m.vertices.position(3), Eigen::Vector3f(0, 1, 0));
}

TEST(StlIo, ReadsAsciiWithAnyLayoutAndSeveralSolids) {
    ScratchDir dir;
    writeFile(dir / "a.stl",
              "solid part\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 1 1 0\n"
              "  endloop\n endfacet\nendsolid part\n"
              "solid second facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 1 0 vertex 0 1 0 endloop endfacet endsolid\n");
    const IndexedMesh m = readMesh(dir / "a.stl");
    EXPECT_EQ(m.vertices.size(), 4u);
    ASSERT_EQ(m.triangles.size(), 2u);
    EXPECT_EQ(m.triangles[1], (Triangle{0, 2, 3}));
}

class StlRoundTrip : public ::testing::TestWithParam<Encoding> {};

TEST_P(StlRoundTrip, KeepsPositionsAndTriangles) {
    ScratchDir dir;
    IndexedMesh mesh = sampleMesh(9, false);
    WriteOptions o;
    o.encoding = GetParam();
    writeMesh(dir / "m.stl", mesh, o);
    const IndexedMesh back = readMesh(dir / "m.stl");
    // Vertices come in order of first use, so compare the triangles' corners.
    ASSERT_EQ(back.vertices.size(), mesh.vertices.size());
    ASSERT_EQ(back.triangles.size(), mesh.triangles.size());
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        for (int k = 0; k < 3; ++k) {
            ASSERT_EQ(back.vertices.position(back.triangles[f][k]), mesh.vertices.position(mesh.triangles[f][k])) << f;
        }
    }
    if (GetParam() == Encoding::Binary) {
        const std::string bytes = readFile(dir / "m.stl");
        EXPECT_EQ(bytes.size(), 84 + 50 * mesh.triangles.size());
        EXPECT_NE(bytes.substr(0, 5), "solid");
    }
}

INSTANTIATE_TEST_SUITE_P(Encodings, StlRoundTrip, ::testing::Values(Encoding::Binary, Encoding::Ascii));

TEST(StlIo, APointCloudCannotBeWrittenAsStl) {
    ScratchDir dir;
    const IoError e = expectIoError([&] { writePointCloud(dir / "c.stl", sampleMesh(3).vertices); });
    EXPECT_TRUE(mentions(e, "STL holds triangles only"));
    EXPECT_FALSE(std::filesystem::exists(dir / "c.stl"));
}

TEST(StlDamage, BinaryWithTheWrongSizeNamesTheCounts) {
    ScratchDir dir;
    std::string bytes = binaryStl("binary", kSquare);
    writeFile(dir / "cut.stl", bytes.substr(0, bytes.size() - 7));
    IoError e = expectIoError([&] { (void)readMesh(dir / "cut.stl"); });
    EXPECT_TRUE(mentions(e, "promises 2 triangles (184 bytes), but the file has 177 bytes (1 whole triangles)"));
    EXPECT_EQ(*e.where().byteOffset, 134u);
    // A cut binary file whose header says "solid" is still recognised as binary.
    bytes = binaryStl("solid named", kSquare);
    writeFile(dir / "cut2.stl", bytes.substr(0, bytes.size() - 7));
    EXPECT_TRUE(mentions(expectIoError([&] { (void)readMesh(dir / "cut2.stl"); }), "binary STL"));
    writeFile(dir / "tiny.stl", "abc");
    EXPECT_TRUE(mentions(expectIoError([&] { (void)readMesh(dir / "tiny.stl"); }), "too short"));
    writeFile(dir / "empty.stl", "");
    EXPECT_TRUE(mentions(expectIoError([&] { (void)readMesh(dir / "empty.stl"); }), "empty"));
}

TEST(StlDamage, NonFiniteBinaryCoordinateIsAnError) {
    ScratchDir dir;
    auto t = kSquare;
    t[1][4] = std::numeric_limits<float>::quiet_NaN();
    writeFile(dir / "nan.stl", binaryStl("b", t));
    const IoError e = expectIoError([&] { (void)readMesh(dir / "nan.stl"); });
    EXPECT_EQ(*e.where().byteOffset, 84u + 50 + 12 + 12);
}

struct StlAsciiDamage {
    const char* text;
    std::uint64_t line;
    const char* says;
};
// Readable test names in ctest: the value printed is what the case checks.
inline void PrintTo(const StlAsciiDamage& c, std::ostream* os) { *os << c.says; }

class StlAsciiErrors : public ::testing::TestWithParam<StlAsciiDamage> {};

TEST_P(StlAsciiErrors, NameTheLine) {
    ScratchDir dir;
    writeFile(dir / "bad.stl", GetParam().text);
    const IoError e = expectIoError([&] { (void)readMesh(dir / "bad.stl"); });
    ASSERT_TRUE(e.where().line.has_value()) << e.what();
    EXPECT_EQ(*e.where().line, GetParam().line) << e.what();
    EXPECT_TRUE(mentions(e, GetParam().says));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, StlAsciiErrors,
    ::testing::Values(
        StlAsciiDamage{"solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n", 6,
                       "expected 'vertex' in facet 0"},
        StlAsciiDamage{"solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 x\nvertex 1 1 0\n", 5,
                       "expected a finite number in facet 0, found 'x'"},
        StlAsciiDamage{"solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nvertex 2 2 2\n"
                       "endloop\nendfacet\nendsolid\n", 7, "expected 'endloop' in facet 0"},
        StlAsciiDamage{"solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n", 8,
                       "without 'endsolid'"},
        StlAsciiDamage{"solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", 5, "the file ends in facet 0"},
        StlAsciiDamage{"solid s\nfacets\n", 2, "expected 'facet' or 'endsolid'"}));

}  // namespace
}  // namespace lithoscan::test
