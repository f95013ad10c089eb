#include "mesh/mesh_stats.h"

#include <gtest/gtest.h>

using namespace lithoscan;

namespace {

IndexedMesh tetrahedron(float offset = 0.f) {
    IndexedMesh m;
    m.vertices.addPoint({offset + 0, 0, 0});
    m.vertices.addPoint({offset + 1, 0, 0});
    m.vertices.addPoint({offset + 0, 1, 0});
    m.vertices.addPoint({offset + 0, 0, 1});
    m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    return m;
}

// An n x n grid of unit squares in z = 0, two triangles each, with the given cells left out.
IndexedMesh grid(int n, const std::vector<std::pair<int, int>>& holes = {}) {
    IndexedMesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.vertices.addPoint({float(i), float(j), 0.f});
    auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            if (std::find(holes.begin(), holes.end(), std::make_pair(i, j)) != holes.end()) continue;
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

}  // namespace

TEST(MeshStats, ClosedTetrahedron) {
    const MeshStats s = computeMeshStats(tetrahedron());
    EXPECT_EQ(s.vertices, 4u);
    EXPECT_EQ(s.faces, 4u);
    EXPECT_EQ(s.edges, 6u);
    EXPECT_EQ(s.boundaryEdges, 0u);
    EXPECT_EQ(s.boundaryLoops, 0u);
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    EXPECT_EQ(s.inconsistentEdges, 0u);
    EXPECT_EQ(s.components, 1u);
    EXPECT_TRUE(s.closed());
    ASSERT_TRUE(s.volume.has_value());
    EXPECT_NEAR(*s.volume, 1.0 / 6.0, 1e-9);
    EXPECT_NEAR(s.area, 1.5 + std::sqrt(3.0) / 2.0, 1e-6);
}

TEST(MeshStats, OpenMeshHasOneLoopAndNoVolume) {
    IndexedMesh m = tetrahedron();
    m.triangles.pop_back();
    const MeshStats s = computeMeshStats(m);
    EXPECT_EQ(s.boundaryEdges, 3u);
    EXPECT_EQ(s.boundaryLoops, 1u);
    EXPECT_FALSE(s.closed());
    EXPECT_FALSE(s.volume.has_value());
}

TEST(MeshStats, GridWithHoles) {
    // Outer border 4*5 = 20 edges; an inner one-cell hole adds 4 edges and a loop; a second
    // hole touching the first at one corner adds 4 more edges and a loop of its own.
    const MeshStats s = computeMeshStats(grid(5, {{1, 1}, {2, 2}}));
    EXPECT_EQ(s.boundaryEdges, 28u);
    EXPECT_EQ(s.boundaryLoops, 3u);
    EXPECT_EQ(s.faces, 2u * 23u);
    // Edges: 2*5*6 grid lines + 25 diagonals, less the two missing diagonals.
    EXPECT_EQ(s.edges, 60u + 25u - 2u);
    EXPECT_EQ(s.components, 1u);
    EXPECT_NEAR(s.area, 23.0, 1e-9);
}

TEST(MeshStats, NonManifoldEdgeIsCounted) {
    IndexedMesh m = tetrahedron();
    m.vertices.addPoint({1, 1, 1});
    m.triangles.push_back({0, 1, 4});
    const MeshStats s = computeMeshStats(m);
    EXPECT_EQ(s.nonManifoldEdges, 1u);
    EXPECT_EQ(s.boundaryEdges, 2u);  // 1-4 and 4-0
    EXPECT_FALSE(s.closed());
}

TEST(MeshStats, FlippedFaceMakesThreeInconsistentEdges) {
    IndexedMesh m = tetrahedron();
    std::swap(m.triangles[2][0], m.triangles[2][1]);
    const MeshStats s = computeMeshStats(m);
    EXPECT_EQ(s.inconsistentEdges, 3u);
    EXPECT_FALSE(s.volume.has_value());
}

TEST(MeshStats, DegenerateFacesAndComponents) {
    IndexedMesh m = tetrahedron();
    IndexedMesh other = tetrahedron(5.f);
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.append(other.vertices);
    for (auto t : other.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    m.vertices.addPoint({0.5f, 0, 0});      // on the edge 0-1: collinear face
    m.vertices.addPoint({9, 9, 9});         // referenced by nothing
    m.triangles.push_back({0, 8, 1});
    m.triangles.push_back({2, 2, 3});
    const MeshStats s = computeMeshStats(m);
    EXPECT_EQ(s.degenerateFaces, 2u);
    EXPECT_EQ(s.components, 2u);
    EXPECT_EQ(s.isolatedVertices, 1u);
    EXPECT_EQ(s.vertices, 10u);
}

TEST(MeshStats, EmptyMesh) {
    const MeshStats s = computeMeshStats(IndexedMesh{});
    EXPECT_EQ(s.faces, 0u);
    EXPECT_EQ(s.components, 0u);
    EXPECT_FALSE(s.closed());
}
