// Writing PLY: what the header declares, and round trips that keep every value (binary) or the
// printed precision (ascii).
#include <gtest/gtest.h>

#include "io/ply_header.h"
#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

void expectSameMesh(const IndexedMesh& a, const IndexedMesh& b) {
    expectSamePositions(a.vertices, b.vertices);
    expectSameNormals(a.vertices, b.vertices);
    ASSERT_TRUE(b.vertices.hasColors());
    EXPECT_EQ(a.vertices.colors(), b.vertices.colors());
    ASSERT_TRUE(b.vertices.hasIntensity());
    EXPECT_EQ(a.vertices.intensity(), b.vertices.intensity());
    ASSERT_TRUE(b.vertices.hasHeads());
    EXPECT_EQ(a.vertices.heads(), b.vertices.heads());
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.faceLabels, b.faceLabels);
}

class PlyRoundTrip : public ::testing::TestWithParam<std::pair<Encoding, Endian>> {};

TEST_P(PlyRoundTrip, KeepsEveryChannelAndLabelExactly) {
    ScratchDir dir;
    const IndexedMesh mesh = sampleMesh(12);
    WriteOptions o;
    o.encoding = GetParam().first;
    o.endian = GetParam().second;
    writeMesh(dir / "m.ply", mesh, o);
    expectSameMesh(mesh, readMesh(dir / "m.ply"));
}

INSTANTIATE_TEST_SUITE_P(Encodings, PlyRoundTrip,
                         ::testing::Values(std::pair{Encoding::Binary, Endian::Little}, std::pair{Encoding::Binary, Endian::Big},
                                           std::pair{Encoding::Ascii, Endian::Little}));

TEST(PlyWriter, DefaultIsBinaryLittleEndianWithTheChannelsDeclared) {
    ScratchDir dir;
    const IndexedMesh mesh = sampleMesh(4);
    writeMesh(dir / "m.ply", mesh);
    const std::string bytes = readFile(dir / "m.ply");
    const io::PlyHeader h = io::parsePlyHeader(bytes, dir / "m.ply");
    EXPECT_EQ(h.encoding, io::PlyEncoding::BinaryLittleEndian);
    ASSERT_EQ(h.elements.size(), 2u);
    const io::PlyElement& v = h.elements[0];
    EXPECT_EQ(v.count, 16u);
    for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "red", "green", "blue", "intensity", "head"}) {
        EXPECT_GE(v.find(name), 0) << name;
    }
    EXPECT_EQ(v.properties[v.find("red")].type, io::PlyType::UInt8);
    const io::PlyElement& f = h.elements[1];
    EXPECT_EQ(f.count, 18u);
    ASSERT_GE(f.find("vertex_indices"), 0);
    ASSERT_GE(f.find("label"), 0);
    EXPECT_EQ(f.properties[f.find("label")].type, io::PlyType::Int32);
    // header + 16 vertices of 32 bytes + 18 faces of 17 bytes, nothing more
    EXPECT_EQ(bytes.size(), h.bodyOffset + 16 * 32 + 18 * 17);
}

TEST(PlyWriter, AsciiKeepsThePrintedPrecision) {
    ScratchDir dir;
    const IndexedMesh mesh = sampleMesh(6);
    WriteOptions o;
    o.encoding = Encoding::Ascii;
    o.precision = 4;
    writeMesh(dir / "m.ply", mesh, o);
    const IndexedMesh back = readMesh(dir / "m.ply");
    ASSERT_EQ(back.vertices.size(), mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const Eigen::Vector3f a = mesh.vertices.position(i), b = back.vertices.position(i);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 5e-4f * std::max(1.f, std::abs(a[k]))) << i;
    }
    EXPECT_NE(back.vertices.position(7), mesh.vertices.position(7));  // 4 digits really are fewer
    EXPECT_EQ(back.faceLabels, mesh.faceLabels);
    EXPECT_EQ(back.vertices.colors(), mesh.vertices.colors());
}

TEST(PlyWriter, OptionsLeaveOutChannels) {
    ScratchDir dir;
    const IndexedMesh mesh = sampleMesh(5);
    WriteOptions o;
    o.writeNormals = o.writeColors = o.writeLabels = o.writeIntensity = o.writeHeads = false;
    writeMesh(dir / "m.ply", mesh, o);
    const IndexedMesh back = readMesh(dir / "m.ply");
    expectSamePositions(mesh.vertices, back.vertices);
    EXPECT_FALSE(back.vertices.hasNormals());
    EXPECT_FALSE(back.vertices.hasColors());
    EXPECT_FALSE(back.vertices.hasIntensity());
    EXPECT_FALSE(back.vertices.hasHeads());
    EXPECT_FALSE(back.hasFaceLabels());
    EXPECT_EQ(back.triangles, mesh.triangles);
}

TEST(PlyWriter, PointCloudHasNoFaceElementAndRoundTrips) {
    ScratchDir dir;
    IndexedMesh mesh = sampleMesh(7);
    writePointCloud(dir / "c.ply", mesh.vertices);
    const io::PlyHeader h = io::parsePlyHeader(readFile(dir / "c.ply"), dir / "c.ply");
    ASSERT_EQ(h.elements.size(), 1u);
    const PointCloud back = readPointCloud(dir / "c.ply");
    expectSamePositions(mesh.vertices, back);
    expectSameNormals(mesh.vertices, back);
}

TEST(PlyWriter, EmptyCloudRoundTrips) {
    ScratchDir dir;
    writePointCloud(dir / "e.ply", PointCloud{});
    EXPECT_TRUE(readPointCloud(dir / "e.ply").empty());
}

TEST(PlyWriter, RefusesInconsistentDataBeforeTouchingTheFile) {
    ScratchDir dir;
    writeFile(dir / "keep.ply", "old");
    IndexedMesh bad = sampleMesh(3);
    bad.triangles.push_back({0, 1, 9});
    EXPECT_THROW(writeMesh(dir / "keep.ply", bad), InvalidArgument);
    bad = sampleMesh(3);
    bad.faceLabels.pop_back();
    EXPECT_THROW(writeMesh(dir / "keep.ply", bad), InvalidArgument);
    WriteOptions o;
    o.precision = 0;
    EXPECT_THROW(writeMesh(dir / "keep.ply", sampleMesh(3), o), InvalidArgument);
    EXPECT_EQ(readFile(dir / "keep.ply"), "old");
}

}  // namespace
}  // namespace lithoscan::test
