#include "geometry/spatial_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace lithoscan;

TEST(SpatialOrder, IsAPermutationThatKeepsNeighboursClose) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.f, 100.f);
    PointCloud c;
    for (int i = 0; i < 20000; ++i) c.addPoint({u(rng), u(rng), u(rng) * 0.1f});
    const auto order = mortonOrder(c);
    std::vector<std::uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (std::uint32_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
    // Consecutive points along the curve are far closer than consecutive points of the input.
    double along = 0, input = 0;
    for (std::size_t i = 1; i < order.size(); ++i) {
        along += (c.position(order[i]) - c.position(order[i - 1])).norm();
        input += (c.position(i) - c.position(i - 1)).norm();
    }
    EXPECT_LT(along * 10, input);
}

TEST(SpatialOrder, CornerCasesAndDeterminism) {
    EXPECT_TRUE(mortonOrder(PointCloud{}).empty());
    PointCloud same;
    for (int i = 0; i < 5; ++i) same.addPoint({1, 1, 1});
    EXPECT_EQ(mortonOrder(same), (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));  // ties keep the input order
    PointCloud line;
    for (int i = 9; i >= 0; --i) line.addPoint({float(i), 0, 0});
    EXPECT_EQ(mortonOrder(line).front(), 9u);
}
