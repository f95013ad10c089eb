// PLY headers: what is accepted, and what is refused with the line it is on.
#include <gtest/gtest.h>

#include "io/ply_header.h"
#include "io_test_util.h"

namespace lithoscan::test {
namespace {

using io::parsePlyHeader;
using io::PlyEncoding;
using io::PlyType;

TEST(PlyHeader, ParsesElementsPropertiesAndTheBodyOffset) {
    const std::string text =
        "ply\r\nformat binary_big_endian 1.0\r\ncomment made by hand\r\nobj_info scanner 3\r\n"
        "element vertex 12\r\nproperty double x\r\nproperty float32 y\r\nproperty int16 z\r\n"
        "element face 3\r\nproperty list uint8 uint vertex_index\r\nend_header\r\nBODY";
    const auto h = parsePlyHeader(text, "h.ply");
    EXPECT_EQ(h.encoding, PlyEncoding::BinaryBigEndian);
    ASSERT_EQ(h.elements.size(), 2u);
    EXPECT_EQ(h.elements[0].name, "vertex");
    EXPECT_EQ(h.elements[0].count, 12u);
    ASSERT_EQ(h.elements[0].properties.size(), 3u);
    EXPECT_EQ(h.elements[0].properties[0].type, PlyType::Float64);
    EXPECT_EQ(h.elements[0].properties[1].type, PlyType::Float32);
    EXPECT_EQ(h.elements[0].properties[2].type, PlyType::Int16);
    EXPECT_EQ(h.elements[0].minBinaryRecordSize(), 14u);
    const auto& list = h.elements[1].properties[0];
    EXPECT_TRUE(list.isList);
    EXPECT_EQ(list.countType, PlyType::UInt8);
    EXPECT_EQ(list.type, PlyType::UInt32);
    EXPECT_EQ(text.substr(h.bodyOffset), "BODY");
    EXPECT_EQ(h.bodyFirstLine, 12u);
}

struct BadHeader {
    const char* text;
    std::uint64_t line;
    const char* says;
};
// Readable test names in ctest: the value printed is what the case checks.
inline void PrintTo(const BadHeader& c, std::ostream* os) { *os << c.says; }

class PlyHeaderErrors : public ::testing::TestWithParam<BadHeader> {};

TEST_P(PlyHeaderErrors, NameTheLineAndTheProblem) {
    const BadHeader& c = GetParam();
    const IoError e = expectIoError([&] { (void)parsePlyHeader(c.text, "bad.ply"); });
    EXPECT_EQ(e.file(), "bad.ply");
    ASSERT_TRUE(e.where().line.has_value()) << e.what();
    EXPECT_EQ(*e.where().line, c.line) << e.what();
    EXPECT_TRUE(mentions(e, c.says));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PlyHeaderErrors,
    ::testing::Values(
        BadHeader{"", 1, "empty"},
        BadHeader{"PK\x03\x04garbage", 1, "expected 'ply'"},
        BadHeader{"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", 4, "end_header"},
        BadHeader{"ply\nformat binary_middle_endian 1.0\nend_header\n", 2, "unknown PLY format"},
        BadHeader{"ply\nformat ascii 2.0\nend_header\n", 2, "version"},
        BadHeader{"ply\nelement vertex 1\nend_header\n", 2, "'format'"},
        BadHeader{"ply\nformat ascii 1.0\nelement vertex -4\nend_header\n", 3, "non-negative"},
        BadHeader{"ply\nformat ascii 1.0\nelement vertex many\nend_header\n", 3, "non-negative"},
        BadHeader{"ply\nformat ascii 1.0\nproperty float x\nend_header\n", 3, "before any element"},
        BadHeader{"ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\nend_header\n", 4, "unknown PLY type"},
        BadHeader{"ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n", 4,
                  "integer type"},
        BadHeader{"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n", 5,
                  "second property"},
        BadHeader{"ply\nformat ascii 1.0\nelement vertex 1\nelement vertex 1\nend_header\n", 4, "second element"},
        BadHeader{"ply\nformat ascii 1.0\nelement vertex 3\nend_header\n", 3, "no properties"},
        BadHeader{"ply\nformat ascii 1.0\nvertex 3\nend_header\n", 3, "unknown PLY header line"}));

}  // namespace
}  // namespace lithoscan::test
