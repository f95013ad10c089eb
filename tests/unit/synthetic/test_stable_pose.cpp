// Resting poses on boxes (probabilities known by symmetry) and on the synthetic tools.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "mesh_checks.h"
#include "synthetic/footprint.h"
#include "synthetic/stable_pose.h"
#include "synthetic/stone_tool.h"

using namespace lithoscan;
using namespace lithoscan::synth;

namespace {

IndexedMesh box(float x, float y, float z) {
    IndexedMesh m;
    for (int i = 0; i < 8; ++i) m.vertices.addPoint(Eigen::Vector3f((i & 1) ? x : 0, (i & 2) ? y : 0, (i & 4) ? z : 0));
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
        m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
    }
    return m;
}

}  // namespace

TEST(SyntheticStablePose, MassPropertiesOfABox) {
    const MassProperties m = massProperties(box(2, 1, 0.5f));
    EXPECT_NEAR(m.volume, 1.0, 1e-9);
    EXPECT_NEAR((m.centreOfMass - Eigen::Vector3d(1, 0.5, 0.25)).norm(), 0.0, 1e-9);
    IndexedMesh inside = box(1, 1, 1);
    for (auto& t : inside.triangles) std::swap(t[1], t[2]);
    EXPECT_NEAR(massProperties(inside).volume, -1.0, 1e-9);
}

TEST(SyntheticStablePose, CubeRestsOnSixFacesEquallyOften) {
    const std::vector<RestingPose> poses = restingPoses(box(1, 1, 1));
    ASSERT_EQ(poses.size(), 6u);
    for (const RestingPose& p : poses) {
        EXPECT_NEAR(p.probability, 1.0 / 6.0, 1e-9);
        EXPECT_NEAR(p.margin, 0.5, 1e-9);
        EXPECT_NEAR(p.height, 0.5, 1e-9);
        EXPECT_EQ(p.support.size(), 4u);
    }
}

TEST(SyntheticStablePose, FlatBoxMostlyLiesFlat) {
    const std::vector<RestingPose> poses = restingPoses(box(2, 1, 0.5f));
    ASSERT_EQ(poses.size(), 6u);
    double sum = 0.0;
    for (const RestingPose& p : poses) sum += p.probability;
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_NEAR(std::abs(poses[0].normal.z()), 1.0, 1e-12);  // the two big faces first
    EXPECT_NEAR(std::abs(poses[1].normal.z()), 1.0, 1e-12);
    EXPECT_GT(poses[1].probability, poses[2].probability);
    EXPECT_NEAR(std::abs(poses[5].normal.x()), 1.0, 1e-12);  // the small ends last
}

TEST(SyntheticStablePose, UnstableFacetsAreNotRestingPoses) {
    // A leaning parallelepiped: 1 x 1 at the bottom, the top shifted 5 mm in x at 10 mm up.
    // Its centre of mass (x = 3) is outside the bottom and the top, so it can only lie on its
    // four sides.
    IndexedMesh m = box(1, 1, 10);
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
        Eigen::Vector3f p = m.vertices.position(i);
        p.x() += 0.5f * p.z();
        m.vertices.setPosition(i, p);
    }
    ASSERT_NEAR(massProperties(m).centreOfMass.x(), 3.0, 1e-6);
    const std::vector<RestingPose> poses = restingPoses(m);
    EXPECT_EQ(poses.size(), 4u);
    double sum = 0.0;
    for (const RestingPose& pose : poses) {
        EXPECT_LT(std::abs(pose.normal.z()), 0.99);
        EXPECT_GT(pose.margin, 0.0);
        sum += pose.probability;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(SyntheticStablePose, ToolsRestWithTheCentreOfMassOverTheirSupport) {
    for (ToolType t : allToolTypes()) {
        ToolOptions o;
        o.type = t;
        o.seed = 3;
        o.targetEdge = 1.0;
        const StoneTool tool = makeStoneTool(o);
        const std::vector<RestingPose> poses = restingPoses(tool.mesh);
        ASSERT_FALSE(poses.empty()) << toolTypeName(t);
        const Eigen::Vector3d com = massProperties(tool.mesh).centreOfMass;
        for (const RestingPose& pose : poses) {
            const Eigen::Matrix3d r = restingRotation(pose, 0.7);
            EXPECT_NEAR((r * pose.normal - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-9);
            double lowest = 1e300;
            for (std::size_t i = 0; i < tool.mesh.vertices.size(); ++i) {
                lowest = std::min(lowest, (r * tool.mesh.vertices.position(i).cast<double>()).z() + pose.offset);
            }
            EXPECT_NEAR(lowest, 0.0, 1e-4) << toolTypeName(t);
            // The centre of mass is above the support polygon.
            std::vector<Eigen::Vector2d> support;
            for (const auto& s : pose.support) support.push_back((r * s).head<2>());
            const Footprint polygon = convexHull2d(support);
            const Eigen::Vector2d c = (r * com).head<2>();
            for (std::size_t k = 0; k < polygon.size(); ++k) {
                const Eigen::Vector2d a = polygon[k], b = polygon[(k + 1) % polygon.size()];
                EXPECT_GE((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x(), 0.0) << toolTypeName(t);
            }
            EXPECT_GT(pose.height, 0.0);
        }
        // Flat tools lie on a broad face: the likeliest pose has its normal near the z axis.
        if (t != ToolType::Chopper && t != ToolType::PotFragment) {
            EXPECT_GT(std::abs(poses.front().normal.z()), 0.8) << toolTypeName(t);
        }
    }
}
