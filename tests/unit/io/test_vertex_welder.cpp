// Merging identical corners into indexed vertices.
#include <array>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "io/vertex_welder.h"

namespace lithoscan::test {
namespace {

TEST(VertexWelder, MergesIdenticalPositionsInFirstSeenOrder) {
    io::VertexWelder w;
    EXPECT_EQ(w.add(1, 2, 3), 0u);
    EXPECT_EQ(w.add(4, 5, 6), 1u);
    EXPECT_EQ(w.add(1, 2, 3), 0u);
    EXPECT_EQ(w.add(0.f, 0.f, 0.f), 2u);
    EXPECT_EQ(w.add(-0.f, 0.f, -0.f), 2u);
    EXPECT_EQ(w.add(1, 2, 3.0000002f), 3u);  // one ulp apart is another vertex
    const PointCloud c = w.takeVertices();
    ASSERT_EQ(c.size(), 4u);
    EXPECT_EQ(c.position(1), Eigen::Vector3f(4, 5, 6));
}

TEST(VertexWelder, StaysCorrectWhileTheTableGrows) {
    io::VertexWelder w(3);
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> coord(0, 59);
    std::map<std::array<int, 3>, std::uint32_t> expected;
    for (int i = 0; i < 200000; ++i) {
        const std::array<int, 3> p{coord(rng), coord(rng), coord(rng) % 7};
        const std::uint32_t index = w.add(float(p[0]), float(p[1]), float(p[2]));
        const auto [it, inserted] = expected.emplace(p, static_cast<std::uint32_t>(expected.size()));
        ASSERT_EQ(index, it->second) << i;
    }
    EXPECT_EQ(w.size(), expected.size());
}

}  // namespace
}  // namespace lithoscan::test
