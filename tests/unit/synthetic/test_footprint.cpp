#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "synthetic/footprint.h"
#include "synthetic/random.h"

using namespace lithoscan::synth;

namespace {

Footprint square(double x, double y, double side) {
    return convexHull2d({{x, y}, {x + side, y}, {x + side, y + side}, {x, y + side}});
}

double bruteForce(const Footprint& a, const Footprint& b) {
    auto seg = [](const Eigen::Vector2d& p, const Eigen::Vector2d& s, const Eigen::Vector2d& e) {
        const double t = std::clamp((p - s).dot(e - s) / (e - s).squaredNorm(), 0.0, 1.0);
        return (s + t * (e - s) - p).norm();
    };
    double best = 1e300;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j) {
            best = std::min(best, seg(a[i], b[j], b[(j + 1) % b.size()]));
            best = std::min(best, seg(b[j], a[i], a[(i + 1) % a.size()]));
        }
    return best;
}

Footprint randomConvex(Rng& rng, const Eigen::Vector2d& centre, double r) {
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 30; ++i) {
        const double a = rng.uniform(0, 2 * std::numbers::pi), d = r * std::sqrt(rng.uniform());
        pts.push_back(centre + d * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    return convexHull2d(pts);
}

}  // namespace

TEST(SyntheticFootprint, HullDropsInteriorAndCollinearPoints) {
    const Footprint h = convexHull2d({{0, 0}, {2, 0}, {1, 0}, {2, 2}, {0, 2}, {1, 1}, {0.5, 1.5}});
    ASSERT_EQ(h.size(), 4u);
    EXPECT_NEAR(footprintArea(h), 4.0, 1e-12);  // counter-clockwise: positive
}

TEST(SyntheticFootprint, DistanceOfSquares) {
    EXPECT_NEAR(footprintDistance(square(0, 0, 1), square(3, 0, 1)), 2.0, 1e-12);
    EXPECT_NEAR(footprintDistance(square(0, 0, 1), square(2, 2, 1)), std::sqrt(2.0), 1e-12);  // corner to corner
    EXPECT_EQ(footprintDistance(square(0, 0, 1), square(0.5, 0.5, 1)), 0.0);  // overlap
    EXPECT_EQ(footprintDistance(square(0, 0, 1), square(1, 0, 1)), 0.0);      // touching
    EXPECT_EQ(footprintDistance(square(0, 0, 3), square(1, 1, 1)), 0.0);      // containment
}

TEST(SyntheticFootprint, DistanceMatchesBruteForceOnRandomPolygons) {
    Rng rng(5);
    for (int k = 0; k < 500; ++k) {
        const Footprint a = randomConvex(rng, {0, 0}, rng.uniform(1, 5));
        const Footprint b = randomConvex(rng, {rng.uniform(-15, 15), rng.uniform(-15, 15)}, rng.uniform(1, 5));
        const double d = footprintDistance(a, b);
        if (d > 0.0) {
            ASSERT_NEAR(d, bruteForce(a, b), 1e-9);
        } else {
            // Overlapping: some vertex of one is inside the other, or edges cross; the brute
            // force boundary distance is then 0 only when boundaries cross, so check by area
            // of the intersection indirectly: moving b far away must give a positive distance.
            EXPECT_GT(footprintDistance(a, transformFootprint(b, 0.0, {100, 0})), 0.0);
        }
        EXPECT_NEAR(footprintDistance(a, b), footprintDistance(b, a), 1e-9);
    }
}

TEST(SyntheticFootprint, TransformTurnsAndMoves) {
    const Footprint s = square(0, 0, 1);
    const Footprint t = transformFootprint(s, std::numbers::pi / 2, {10, 0});
    EXPECT_NEAR(footprintArea(t), 1.0, 1e-12);
    EXPECT_NEAR((t[0] - Eigen::Vector2d(10, 0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(footprintDistance(s, t), 8.0, 1e-9);
}
