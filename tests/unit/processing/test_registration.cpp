// The artifact frame: centroid origin, principal axes with the documented signs, and the board
// transform that takes the artifact back exactly.
#include "processing/registration.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "base/error.h"

using namespace lithoscan;

namespace {

// A box of points 40 x 20 x 6 mm, turned about z by `turn` and lifted.
PointCloud box(double turn, const Eigen::Vector3d& at) {
    PointCloud c;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 20; ++j)
            for (int k = 0; k <= 6; k += 6) c.addPoint((R * Eigen::Vector3d(i - 20.0, j - 10.0, k - 3.0) + at).cast<float>());
    return c;
}

}  // namespace

TEST(Registration, AxesByLengthWidthThicknessWithTheDocumentedSigns) {
    for (double turn : {0.3, 2.0, -2.5, 3.1}) {
        const Eigen::Vector3d at(500, 200, 3);
        PointCloud c = box(turn, at);
        const proc::ArtifactFrame f = proc::artifactFrame(c);
        EXPECT_NEAR((f.origin - at).norm(), 0, 1e-4);
        const Eigen::Vector3d ex = f.rotation.col(0), ez = f.rotation.col(2);
        EXPECT_NEAR(std::abs(ex.dot(Eigen::Vector3d(std::cos(turn), std::sin(turn), 0))), 1, 1e-9);
        EXPECT_GT(ex.x(), 0);
        EXPECT_NEAR(ez.z(), 1, 1e-9);
        EXPECT_NEAR(f.rotation.determinant(), 1, 1e-9);
        EXPECT_NEAR(f.extent.x(), 40, 1e-3);
        EXPECT_NEAR(f.extent.y(), 20, 1e-3);
        EXPECT_NEAR(f.extent.z(), 6, 1e-3);
    }
}

TEST(Registration, TheBoardTransformGivesThePointsBack) {
    PointCloud c = box(0.7, {100, 50, 3});
    const PointCloud board = c.clone();
    const proc::ArtifactFrame f = proc::artifactFrame(c);
    proc::toArtifactFrame(c, f);
    const proc::ArtifactFrame again = proc::artifactFrame(c);
    EXPECT_NEAR(again.origin.norm(), 0, 1e-4);
    EXPECT_NEAR((again.rotation - Eigen::Matrix3d::Identity()).norm(), 0, 1e-6);
    proc::toBoardFrame(c, f);
    double worst = 0;
    for (std::size_t i = 0; i < c.size(); ++i) worst = std::max(worst, double((c.position(i) - board.position(i)).norm()));
    EXPECT_LT(worst, 1e-4);
    const Eigen::Matrix4d m = f.boardFromArtifact();
    EXPECT_NEAR((m.topLeftCorner<3, 3>() - f.rotation).norm(), 0, 0);
}

TEST(Registration, TooFewPoints) {
    PointCloud c;
    c.addPoint({0, 0, 0});
    EXPECT_THROW(proc::artifactFrame(c), InvalidArgument);
}
