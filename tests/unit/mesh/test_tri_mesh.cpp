#include "mesh/tri_mesh.h"

#include <gtest/gtest.h>

using namespace lithoscan;

namespace {

// A tetrahedron with outward faces, labelled 1..4.
IndexedMesh tetrahedron() {
    IndexedMesh m;
    m.vertices.addPoint({0, 0, 0});
    m.vertices.addPoint({1, 0, 0});
    m.vertices.addPoint({0, 1, 0});
    m.vertices.addPoint({0, 0, 1});
    m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    m.faceLabels = {1, 2, 3, 4};
    return m;
}

}  // namespace

TEST(TriMesh, RoundTripKeepsFacesAndLabels) {
    const IndexedMesh in = tetrahedron();
    TriMeshConversion report;
    const TriMesh mesh = toTriMesh(in, &report);
    EXPECT_EQ(mesh.n_vertices(), 4u);
    EXPECT_EQ(mesh.n_faces(), 4u);
    EXPECT_EQ(report.facesOnDuplicatedVertices, 0u);
    const IndexedMesh out = toIndexedMesh(mesh);
    ASSERT_EQ(out.triangles.size(), 4u);
    EXPECT_EQ(out.faceLabels, in.faceLabels);
    for (std::size_t f = 0; f < 4; ++f) {
        // Same cyclic order (OpenMesh may start a face at another vertex).
        const auto& a = in.triangles[f];
        const auto& b = out.triangles[f];
        const bool same = (a == b) || (a == Triangle{b[1], b[2], b[0]}) || (a == Triangle{b[2], b[0], b[1]});
        EXPECT_TRUE(same) << "face " << f;
    }
}

TEST(TriMesh, NonManifoldFacesAreKeptOnCopiedVertices) {
    IndexedMesh m = tetrahedron();
    m.vertices.addPoint({1, 1, 1});
    m.triangles.push_back({0, 1, 4});  // a third face on edge 0-1
    m.faceLabels.push_back(9);
    TriMeshConversion report;
    const TriMesh mesh = toTriMesh(m, &report);
    EXPECT_EQ(mesh.n_faces(), 5u);
    EXPECT_EQ(report.facesOnDuplicatedVertices, 1u);
    const IndexedMesh out = toIndexedMesh(mesh);
    EXPECT_EQ(std::count(out.faceLabels.begin(), out.faceLabels.end(), 9), 1);
}

TEST(TriMesh, FacesWithRepeatedVerticesAreDroppedAndCounted) {
    IndexedMesh m = tetrahedron();
    m.triangles.push_back({1, 1, 2});
    m.faceLabels.push_back(5);
    TriMeshConversion report;
    const TriMesh mesh = toTriMesh(m, &report);
    EXPECT_EQ(mesh.n_faces(), 4u);
    EXPECT_EQ(report.droppedDegenerateFaces, 1u);
}

TEST(TriMesh, LabelPropertyIsPersistentAndSurvivesCopies) {
    TriMesh mesh = toTriMesh(tetrahedron());
    EXPECT_TRUE(mesh.property(mesh.labelProperty()).persistent());
    const TriMesh copy = mesh;
    EXPECT_EQ(copy.faceLabel(copy.face_handle(2)), 3);
    mesh.setFaceLabel(mesh.face_handle(2), 7);
    EXPECT_EQ(copy.faceLabel(copy.face_handle(2)), 3);
}

TEST(TriMesh, NormalsPointOutward) {
    const TriMesh mesh = toTriMesh(tetrahedron());
    // Face 0 lies in z = 0 and must face down, away from the solid.
    EXPECT_LT(mesh.normal(mesh.face_handle(0))[2], -0.99f);
}
