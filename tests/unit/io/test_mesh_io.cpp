// The public entry points: dispatch by extension, points from mesh files, writing across
// formats, and what each format keeps.
#include <gtest/gtest.h>

#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

class MeshFileAsPoints : public ::testing::TestWithParam<const char*> {};

TEST_P(MeshFileAsPoints, YieldsItsVertices) {
    ScratchDir dir;
    const IndexedMesh mesh = sampleMesh(5, false);
    const auto path = dir / (std::string("m") + GetParam());
    writeMesh(path, mesh);
    const PointCloud points = readPointCloud(path);
    ASSERT_EQ(points.size(), mesh.vertices.size());
    // STL orders vertices by first use; compare as sets of positions.
    std::vector<std::array<float, 3>> a, b;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto p = mesh.vertices.position(i), q = points.position(i);
        a.push_back({p.x(), p.y(), p.z()});
        b.push_back({q.x(), q.y(), q.z()});
    }
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b);
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshFileAsPoints, ::testing::Values(".ply", ".obj", ".off", ".stl", ".om"));

TEST(MeshIo, PointFormatGivesAMeshWithoutFaces) {
    ScratchDir dir;
    writePointCloud(dir / "c.pcd", sampleMesh(3).vertices);
    const IndexedMesh m = readMesh(dir / "c.pcd");
    EXPECT_EQ(m.vertices.size(), 9u);
    EXPECT_TRUE(m.triangles.empty());
    EXPECT_TRUE(toTriMesh(m).n_faces() == 0);
}

TEST(MeshIo, AFileInAnotherFormatThanItsNameIsAnErrorNotGarbage) {
    ScratchDir dir;
    writeMesh(dir / "m.ply", sampleMesh(3));
    std::filesystem::copy_file(dir / "m.ply", dir / "m.off");
    std::filesystem::copy_file(dir / "m.ply", dir / "m.xyz");
    std::filesystem::copy_file(dir / "m.ply", dir / "m.obj");
    std::filesystem::copy_file(dir / "m.ply", dir / "m.pcd");
    std::filesystem::copy_file(dir / "m.ply", dir / "m.stl");
    std::filesystem::copy_file(dir / "m.ply", dir / "m.om");
    for (const char* name : {"m.off", "m.xyz", "m.obj", "m.pcd", "m.stl", "m.om"}) {
        const IoError e = expectIoError([&] { (void)readMesh(dir / name); });
        EXPECT_EQ(e.file(), dir / name);
        EXPECT_TRUE(e.where().line || e.where().byteOffset) << e.what();
    }
}

TEST(MeshIo, UnknownExtensionIsRefusedForReadingAndWriting) {
    ScratchDir dir;
    EXPECT_THROW((void)readMesh(dir / "m.las"), IoError);
    EXPECT_THROW(writeMesh(dir / "m.las", sampleMesh(2)), IoError);
    EXPECT_FALSE(std::filesystem::exists(dir / "m.las"));
}

}  // namespace
}  // namespace lithoscan::test
