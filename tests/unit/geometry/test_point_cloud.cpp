#include "geometry/point_cloud.h"

#include <gtest/gtest.h>

using namespace lithoscan;

TEST(PointCloud, AddPointKeepsChannelsAligned) {
    PointCloud c;
    c.enableHeads();
    c.addPoint({1, 2, 3});
    c.addPoint({4, 5, 6}, {0, 0, 1});  // switches normals on for all points
    ASSERT_EQ(c.size(), 2u);
    EXPECT_TRUE(c.hasNormals());
    EXPECT_EQ(c.nxs().size(), 2u);
    EXPECT_EQ(c.normal(0), Eigen::Vector3f::Zero());
    EXPECT_EQ(c.normal(1), Eigen::Vector3f(0, 0, 1));
    EXPECT_EQ(c.heads().size(), 2u);
    EXPECT_EQ(c.head(1), Head::Unknown);
    EXPECT_EQ(c.position(1), Eigen::Vector3f(4, 5, 6));
}

TEST(PointCloud, BoundsCoverEveryPoint) {
    PointCloud c;
    EXPECT_TRUE(c.bounds().empty());
    c.addPoint({-1, 2, 0.5f});
    c.addPoint({3, -4, 2});
    const Aabb b = c.bounds();
    EXPECT_EQ(b.min, Eigen::Vector3f(-1, -4, 0.5f));
    EXPECT_EQ(b.max, Eigen::Vector3f(3, 2, 2));
    EXPECT_TRUE(b.contains({0, 0, 1}));
    EXPECT_FALSE(b.contains({0, 0, 3}));
}

TEST(PointCloud, AppendKeepsChannelsOfEitherSide) {
    PointCloud a;
    a.enableHeads();
    a.addPoint({0, 0, 0});
    a.setHead(0, Head::C);
    PointCloud b;
    b.addPoint({1, 1, 1}, {0, 1, 0});
    b.enableIntensity();
    b.intensity()[0] = 0.75f;
    a.append(b);
    ASSERT_EQ(a.size(), 2u);
    EXPECT_EQ(a.head(0), Head::C);
    EXPECT_EQ(a.head(1), Head::Unknown);
    EXPECT_EQ(a.normal(0), Eigen::Vector3f::Zero());
    EXPECT_EQ(a.normal(1), Eigen::Vector3f(0, 1, 0));
    EXPECT_FLOAT_EQ(a.intensity()[0], 0.f);
    EXPECT_FLOAT_EQ(a.intensity()[1], 0.75f);
}

TEST(PointCloud, CloneIsIndependentAndMoveEmpties) {
    PointCloud a;
    a.addPoint({1, 2, 3});
    PointCloud b = a.clone();
    b.setPosition(0, {9, 9, 9});
    EXPECT_EQ(a.position(0), Eigen::Vector3f(1, 2, 3));
    PointCloud c = std::move(b);
    EXPECT_EQ(c.position(0), Eigen::Vector3f(9, 9, 9));
    static_assert(!std::is_copy_constructible_v<PointCloud>, "copies must be explicit");
    static_assert(std::is_nothrow_move_constructible_v<PointCloud>);
}

TEST(PointCloud, SelectPicksPointsWithAllChannels) {
    PointCloud a;
    a.enableColors();
    for (int i = 0; i < 5; ++i) {
        a.addPoint({float(i), 0, 0});
        a.colors()[i] = Rgb{std::uint8_t(i), 0, 0};
    }
    const std::uint32_t pick[] = {4, 1};
    const PointCloud s = a.select(pick);
    ASSERT_EQ(s.size(), 2u);
    EXPECT_EQ(s.position(0).x(), 4.f);
    EXPECT_EQ(s.colors()[1][0], 1);
    EXPECT_FALSE(s.hasNormals());
}

TEST(PointCloud, ResizeAndClearRememberChannels) {
    PointCloud a;
    a.enableNormals();
    a.resize(3);
    EXPECT_EQ(a.nzs().size(), 3u);
    a.clear();
    EXPECT_TRUE(a.empty());
    EXPECT_TRUE(a.hasNormals());
    a.addPoint({1, 1, 1});
    EXPECT_EQ(a.nxs().size(), 1u);
}
