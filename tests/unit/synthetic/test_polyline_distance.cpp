#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "synthetic/polyline_distance.h"
#include "synthetic/random.h"

using namespace lithoscan::synth;

namespace {

double bruteForce(const Polygon2& p, const Eigen::Vector2d& q) {
    double best = 1e300;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Eigen::Vector2d a = p[i], b = p[(i + 1) % p.size()];
        const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        best = std::min(best, (a + t * (b - a) - q).norm());
    }
    return best;
}

}  // namespace

TEST(SyntheticPolylineDistance, MatchesBruteForceInsideAndOutside) {
    Polygon2 star;
    for (int i = 0; i < 400; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 400;
        const double r = 30.0 * (1.0 + 0.3 * std::cos(5 * a)) * (i % 2 ? 1.0 : 0.98);
        star.emplace_back(2.0 * r * std::cos(a), r * std::sin(a));
    }
    const PolylineDistance distance(star, 1.5, 1e9);
    Rng rng(3);
    for (int k = 0; k < 3000; ++k) {
        const Eigen::Vector2d q(rng.uniform(-90, 90), rng.uniform(-50, 50));
        ASSERT_NEAR(distance(q), bruteForce(star, q), 1e-9) << q.transpose();
    }
}

TEST(SyntheticPolylineDistance, ReportsTheCapBeyondIt) {
    Polygon2 square = {{-50, -50}, {50, -50}, {50, 50}, {-50, 50}};
    const PolylineDistance distance(square, 2.0, 10.0);
    EXPECT_DOUBLE_EQ(distance({0, 0}), 10.0);
    EXPECT_NEAR(distance({45, 0}), 5.0, 1e-12);
    EXPECT_NEAR(distance({49.5, 49.0}), 0.5, 1e-12);
    EXPECT_NEAR(distance({200, 0}), 10.0, 1e-12);  // outside the grid, capped too
}
