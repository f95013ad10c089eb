// PCD files as PCL writes them: fields, organised clouds with holes, packed colours, damage.
#include <bit>
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

template <class T>
void put(std::string& s, T v) {
    s.append(reinterpret_cast<const char*>(&v), sizeof(T));  // the test host is little endian
}

TEST(PcdIo, ReadsAnOrganisedAsciiCloudAndDropsItsHoles) {
    ScratchDir dir;
    writeFile(dir / "o.pcd",
              "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\n"
              "COUNT 1 1 1 1\nWIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n"
              "0.5 1 2 4278190335\nnan nan nan 0\n3 4 5 4.2108e+06\n6 7 8 16711680\n");
    const PointCloud c = readPointCloud(dir / "o.pcd");
    ASSERT_EQ(c.size(), 3u);
    EXPECT_EQ(c.position(1), Eigen::Vector3f(3, 4, 5));
    ASSERT_TRUE(c.hasColors());
    EXPECT_EQ(c.colors()[0], (Rgb{0, 0, 255}));      // 0xFF0000FF: alpha, then 0x0000FF
    EXPECT_EQ(c.colors()[2], (Rgb{255, 0, 0}));
    const auto bits = std::bit_cast<std::uint32_t>(4.2108e+06f);  // an older writer's float rgb
    EXPECT_EQ(c.colors()[1], (Rgb{static_cast<std::uint8_t>(bits >> 16), static_cast<std::uint8_t>(bits >> 8),
                                  static_cast<std::uint8_t>(bits)}));
}

TEST(PcdIo, ReadsBinaryWithNormalsIntensityAndSkipsOtherFields) {
    ScratchDir dir;
    std::string s = "VERSION .7\nFIELDS x y z normal_x normal_y normal_z curvature intensity fpfh _ label\n"
                    "SIZE 4 4 4 4 4 4 4 2 4 1 4\nTYPE F F F F F F F U F U I\nCOUNT 1 1 1 1 1 1 1 1 33 3 1\n"
                    "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n";
    for (int i = 0; i < 3; ++i) {
        put(s, 1.5f * i);
        put(s, i == 1 ? std::numeric_limits<float>::quiet_NaN() : -2.f);
        put(s, 0.25f);
        put(s, 0.f);
        put(s, 1.f);
        put(s, 0.f);
        put(s, 0.01f);
        put(s, static_cast<std::uint16_t>(1000 + i));
        for (int k = 0; k < 33; ++k) put(s, 9.f);
        s.append(3, '\x7f');
        put(s, static_cast<std::int32_t>(-1));
    }
    writeFile(dir / "b.pcd", s);
    const PointCloud c = readPointCloud(dir / "b.pcd");
    ASSERT_EQ(c.size(), 2u);  // the NaN point is dropped
    EXPECT_EQ(c.position(1), Eigen::Vector3f(3, -2, 0.25f));
    ASSERT_TRUE(c.hasNormals());
    EXPECT_EQ(c.normal(1), Eigen::Vector3f(0, 1, 0));
    ASSERT_TRUE(c.hasIntensity());
    EXPECT_EQ(c.intensity()[1], 1002.f);
    EXPECT_FALSE(c.hasColors());
}

class PcdRoundTrip : public ::testing::TestWithParam<Encoding> {};

TEST_P(PcdRoundTrip, KeepsPositionsNormalsColoursAndIntensity) {
    ScratchDir dir;
    const PointCloud cloud = sampleMesh(8).vertices.clone();
    WriteOptions o;
    o.encoding = GetParam();
    writePointCloud(dir / "c.pcd", cloud, o);
    const PointCloud back = readPointCloud(dir / "c.pcd");
    expectSamePositions(cloud, back);
    expectSameNormals(cloud, back);
    EXPECT_EQ(back.colors(), cloud.colors());
    EXPECT_EQ(back.intensity(), cloud.intensity());
}

INSTANTIATE_TEST_SUITE_P(Encodings, PcdRoundTrip, ::testing::Values(Encoding::Binary, Encoding::Ascii));

const char* kHeader3 = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\n";

TEST(PcdDamage, BinaryCompressedIsRefusedClearly) {
    ScratchDir dir;
    writeFile(dir / "z.pcd", std::string(kHeader3) + "DATA binary_compressed\n\x10\x00\x00\x00");
    const IoError e = expectIoError([&] { (void)readPointCloud(dir / "z.pcd"); });
    EXPECT_TRUE(mentions(e, "binary_compressed (LZF) is not supported"));
    EXPECT_EQ(*e.where().line, 8u);
}

TEST(PcdDamage, ShortBinaryDataNamesTheByte) {
    ScratchDir dir;
    const std::string header = std::string(kHeader3) + "DATA binary\n";
    std::string body;
    for (int i = 0; i < 8; ++i) put(body, float(i));
    writeFile(dir / "s.pcd", header + body);
    const IoError e = expectIoError([&] { (void)readPointCloud(dir / "s.pcd"); });
    EXPECT_TRUE(mentions(e, "promises 3 points of 12 bytes, but the data holds 2"));
    EXPECT_EQ(*e.where().byteOffset, header.size() + 24);
}

struct PcdTextDamage {
    std::string text;
    std::uint64_t line;
    const char* says;
};
// Readable test names in ctest: the value printed is what the case checks.
inline void PrintTo(const PcdTextDamage& c, std::ostream* os) { *os << c.says; }

class PcdErrors : public ::testing::TestWithParam<PcdTextDamage> {};

TEST_P(PcdErrors, NameTheLine) {
    ScratchDir dir;
    writeFile(dir / "bad.pcd", GetParam().text);
    const IoError e = expectIoError([&] { (void)readPointCloud(dir / "bad.pcd"); });
    ASSERT_TRUE(e.where().line.has_value()) << e.what();
    EXPECT_EQ(*e.where().line, GetParam().line) << e.what();
    EXPECT_TRUE(mentions(e, GetParam().says));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PcdErrors,
    ::testing::Values(
        PcdTextDamage{"", 1, "empty"},
        PcdTextDamage{"GARBAGE 1 2\n", 1, "unknown PCD header line"},
        PcdTextDamage{"FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n", 5, "SIZE, TYPE and COUNT"},
        PcdTextDamage{"FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nDATA ascii\n1 2 3\n", 5, "unknown TYPE 'Q'"},
        PcdTextDamage{"FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n", 5, "cannot have SIZE 3"},
        PcdTextDamage{"FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n", 5, "lacks a field x, y or z"},
        PcdTextDamage{"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n", 7, "differs from WIDTH x HEIGHT"},
        PcdTextDamage{"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n", 4, "without a DATA line"},
        PcdTextDamage{std::string(kHeader3) + "DATA ascii\n1 2 3\n4 5\n7 8 9\n", 10, "ends before field 'z'"},
        PcdTextDamage{std::string(kHeader3) + "DATA ascii\n1 2 3\n4 5 6 7\n7 8 9\n", 10, "more than the 3 values"},
        PcdTextDamage{std::string(kHeader3) + "DATA ascii\n1 2 3\n4 five 6\n7 8 9\n", 10, "expected a number for field 'y'"},
        PcdTextDamage{std::string(kHeader3) + "DATA ascii\n1 2 3\n4 5 6\n", 11, "ends before point 2 of 3"},
        PcdTextDamage{std::string(kHeader3) + "DATA ascii\n1 2 3\n4 5 6\n7 8 9\n1 1 1\n", 12, "POINTS too small"},
        PcdTextDamage{"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 5000000000\nDATA ascii\n1 2 3\n", 5, "only 6 bytes"}));

}  // namespace
}  // namespace lithoscan::test
