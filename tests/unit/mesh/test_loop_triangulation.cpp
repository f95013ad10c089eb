// Loop triangulation (loop_triangulation.h): the minimum-area closing and its hooks; the
// half-edge table it and hole filling's point insertion share (half_edge_table.h).
#include "mesh/loop_triangulation.h"

#include <gtest/gtest.h>

#include <vector>

#include "mesh/half_edge_table.h"

using namespace lithoscan;

namespace {

bool hasDiagonal(const std::vector<Triangle>& faces, std::uint32_t a, std::uint32_t b) {
    for (const Triangle& t : faces) {
        bool ha = false, hb = false;
        for (std::uint32_t v : t) ha |= v == a, hb |= v == b;
        if (ha && hb) return true;
    }
    return false;
}

}  // namespace

TEST(LoopTriangulation, TheLeastAreaDiagonalOfAFoldedSquare) {
    // A square folded along 1-3 (vertex 2 lifted): the patch over 1-3 has less area than the
    // one over 0-2, which is the one chosen when faces with 1 and 3 are not admissible.
    const std::vector<Eigen::Vector3f> pts{{0, 0, 0}, {1, 0, 0}, {1, 1, 0.8f}, {0, 1, 0}};
    const std::vector<std::uint32_t> loop{0, 1, 2, 3};
    const LoopPatch free = triangulateLoop(pts, loop);
    ASSERT_TRUE(free.closed);
    ASSERT_EQ(free.faces.size(), 2u);
    const bool over13 = hasDiagonal(free.faces, 1, 3) && !hasDiagonal(free.faces, 0, 2);
    LoopTriangulationOptions o;
    // Refuse whichever diagonal the free patch took.
    const std::uint32_t x = over13 ? 1 : 0, y = over13 ? 3 : 2;
    o.admissible = [&](const Triangle& t) {
        bool hx = false, hy = false;
        for (std::uint32_t v : t) hx |= v == x, hy |= v == y;
        return !(hx && hy);
    };
    const LoopPatch held = triangulateLoop(pts, loop, {}, {}, {}, o);
    ASSERT_TRUE(held.closed);
    EXPECT_FALSE(hasDiagonal(held.faces, x, y));
    // Nothing admissible: no patch.
    o.admissible = [](const Triangle&) { return false; };
    EXPECT_FALSE(triangulateLoop(pts, loop, {}, {}, {}, o).closed);
}

TEST(HalfEdgeTable, InsertAssignEraseAndGrow) {
    HalfEdgeTable t(2);
    for (std::uint32_t i = 0; i < 500; ++i) t.insert(halfEdgeKey(i, i + 1), i);
    for (std::uint32_t i = 0; i < 500; ++i) {
        ASSERT_NE(t.find(halfEdgeKey(i, i + 1)), nullptr);
        EXPECT_EQ(*t.find(halfEdgeKey(i, i + 1)), i);
        EXPECT_FALSE(t.contains(halfEdgeKey(i + 1, i)));
    }
    t.insert(halfEdgeKey(3, 4), 99);  // insert keeps the first value
    EXPECT_EQ(*t.find(halfEdgeKey(3, 4)), 3u);
    t.assign(halfEdgeKey(3, 4), 99);  // assign replaces it
    EXPECT_EQ(*t.find(halfEdgeKey(3, 4)), 99u);
    t.erase(halfEdgeKey(3, 4));
    EXPECT_FALSE(t.contains(halfEdgeKey(3, 4)));
    EXPECT_TRUE(t.contains(halfEdgeKey(4, 5)));  // past the tombstone
    t.assign(halfEdgeKey(3, 4), 7);
    EXPECT_EQ(*t.find(halfEdgeKey(3, 4)), 7u);
}
