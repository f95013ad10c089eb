#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "synthetic/outline.h"

using namespace lithoscan::synth;

namespace {

Polygon2 circle(double r, int n) {
    Polygon2 p;
    for (int i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * i / n;
        p.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    return p;
}

}  // namespace

TEST(SyntheticOutline, BSplineOfASquareIsSmoothConvexAndInside) {
    const Polygon2 square = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    const Polygon2 curve = closedBSpline(square, 32);
    ASSERT_EQ(curve.size(), 128u);
    EXPECT_GT(signedArea(curve), 0.0);  // counter-clockwise like its control polygon
    EXPECT_LT(signedArea(curve), 4.0);
    for (const auto& p : curve) {
        EXPECT_LE(std::abs(p.x()), 1.0 + 1e-12);
        EXPECT_LE(std::abs(p.y()), 1.0 + 1e-12);
    }
    EXPECT_TRUE(isStarShaped(curve, Eigen::Vector2d::Zero()));
    EXPECT_NEAR(areaCentroid(curve).norm(), 0.0, 1e-9);
}

TEST(SyntheticOutline, StarShapedness) {
    EXPECT_TRUE(isStarShaped(circle(2, 50), Eigen::Vector2d(0.5, 0.3)));
    EXPECT_FALSE(isStarShaped(circle(2, 50), Eigen::Vector2d(3, 0)));  // centre outside
    Polygon2 clockwise = circle(2, 50);
    std::reverse(clockwise.begin(), clockwise.end());
    EXPECT_FALSE(isStarShaped(clockwise, Eigen::Vector2d::Zero()));
    // A C shape: the rays from its centre cross the inner arc and the outer arc.
    Polygon2 c;
    for (int i = 0; i <= 20; ++i) c.emplace_back(3 * std::cos(0.3 + 5.7 * i / 20), 3 * std::sin(0.3 + 5.7 * i / 20));
    for (int i = 20; i >= 0; --i) c.emplace_back(2 * std::cos(0.3 + 5.7 * i / 20), 2 * std::sin(0.3 + 5.7 * i / 20));
    EXPECT_FALSE(isStarShaped(c, Eigen::Vector2d::Zero()));
}

TEST(SyntheticOutline, ResamplingSpacesPointsEquallyByArcLength) {
    const Polygon2 rect = {{0, 0}, {4, 0}, {4, 1}, {0, 1}};
    const Polygon2 r = resampleByArcLength(rect, 20);
    ASSERT_EQ(r.size(), 20u);
    EXPECT_NEAR(perimeter(r), 10.0, 1e-9);  // the corners are hit: 10 / 20 divides 4 and 1
    for (std::size_t i = 0; i < r.size(); ++i) EXPECT_NEAR((r[(i + 1) % r.size()] - r[i]).norm(), 0.5, 1e-9);
    EXPECT_TRUE(pointAtFraction(r, 0.25).isApprox(Eigen::Vector2d(2.5, 0.0)) ||
                (pointAtFraction(r, 0.25) - Eigen::Vector2d(2.5, 0.0)).norm() < 1e-9);
    EXPECT_NEAR((pointAtFraction(r, 0.0) - r[0]).norm(), 0.0, 1e-12);
    EXPECT_NEAR((pointAtFraction(r, 1.0) - r[0]).norm(), 0.0, 1e-12);  // periodic
}

TEST(SyntheticOutline, ScallopsNotchTheMarginByTheirDepth) {
    Polygon2 p = circle(10, 2000);
    double total = 0.0;
    const std::vector<double> s = arcLengths(p, &total);
    cutScallops(p, {{s[500], 2.0, 0.3}});
    EXPECT_NEAR(p[500].norm(), 9.7, 1e-9);     // full depth at the centre
    EXPECT_NEAR(p[0].norm(), 10.0, 1e-12);     // untouched far away
    EXPECT_LT(p[510].norm(), 10.0);
    EXPECT_GT(p[510].norm(), 9.7);
    EXPECT_TRUE(isStarShaped(p, Eigen::Vector2d::Zero()));
    // Across the seam of the closed outline.
    Polygon2 q = circle(10, 2000);
    cutScallops(q, {{total - 0.1, 2.0, 0.5}});
    EXPECT_LT(q[0].norm(), 10.0);
    EXPECT_LT(q[1999].norm(), 10.0);
}

TEST(SyntheticOutline, RadialPerturbationFollowsTheHarmonics) {
    Polygon2 p = circle(10, 360);
    perturbRadially(p, {{2, 0.1, 0.0}});
    EXPECT_NEAR(p[0].norm(), 11.0, 1e-9);   // theta = 0: 1 + 0.1 cos 0
    EXPECT_NEAR(p[90].norm(), 9.0, 1e-9);   // theta = 90 deg: cos 180 = -1
    EXPECT_TRUE(isStarShaped(p, Eigen::Vector2d::Zero()));
}
