// The self-intersection test the repair tests rely on: it must find what is there.
#include "repair/self_intersection.h"

#include <gtest/gtest.h>

using namespace lithoscan;
using namespace lithoscan::repair;

namespace {
IndexedMesh mesh(std::vector<Eigen::Vector3f> p, std::vector<Triangle> t) {
    IndexedMesh m;
    for (const auto& q : p) m.vertices.addPoint(q);
    m.triangles = std::move(t);
    return m;
}
}  // namespace

TEST(SelfIntersection, ClosedTetrahedronHasNone) {
    const IndexedMesh m = mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}});
    EXPECT_EQ(findSelfIntersections(m).pairs, 0u);
}

TEST(SelfIntersection, FindsTwoTrianglesThatCutThroughEachOther) {
    const IndexedMesh m = mesh({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5f, 0.5f, -1}, {0.5f, 0.5f, 1}, {1.5f, 1.5f, 1}},
                               {{0, 1, 2}, {3, 4, 5}});
    EXPECT_EQ(findSelfIntersections(m).pairs, 1u);
    const std::uint32_t only[] = {1};
    EXPECT_EQ(findSelfIntersections(m, only).pairs, 1u);
}

TEST(SelfIntersection, FindsAFoldAndAnOverlapInOnePlane) {
    // Folded over a shared edge: both third vertices on one side.
    const IndexedMesh fold = mesh({{0, 0, 0}, {1, 0, 0}, {0.3f, 1, 0}, {0.6f, 0.5f, 0}}, {{0, 1, 2}, {1, 0, 3}});
    EXPECT_EQ(findSelfIntersections(fold).pairs, 1u);
    // Sharing a vertex and overlapping in their plane.
    const IndexedMesh over = mesh({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 1, 0}, {1, 2, 0}}, {{0, 1, 2}, {0, 3, 4}});
    EXPECT_EQ(findSelfIntersections(over).pairs, 1u);
    // Two flat neighbours that only share their edge.
    const IndexedMesh flat = mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1, 2}, {1, 3, 2}});
    EXPECT_EQ(findSelfIntersections(flat).pairs, 0u);
}
