// The heightfield construction on designs whose answer is known in closed form.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "base/error.h"
#include "mesh_checks.h"
#include "synthetic/heightfield_tool.h"

using namespace lithoscan;
using namespace lithoscan::synth;

namespace {

constexpr double kPi = std::numbers::pi;

Polygon2 circle(double r, int n = 4096) {
    Polygon2 p;
    for (int i = 0; i < n; ++i) p.emplace_back(r * std::cos(2 * kPi * i / n), r * std::sin(2 * kPi * i / n));
    return p;
}

HeightfieldDesign disc(double slopeTop, double slopeBottom) {
    HeightfieldDesign d;
    d.outline = circle(10.0);
    d.sides[0].height = 2.0;
    d.sides[0].slope = d.sides[0].frontSlope = slopeTop;
    d.sides[1].height = 1.5;
    d.sides[1].slope = d.sides[1].frontSlope = slopeBottom;
    return d;
}

void expectClosedManifold(const IndexedMesh& m) {
    const test::Topology t = test::checkTopology(m);
    EXPECT_EQ(t.boundaryEdges, 0u);
    EXPECT_EQ(t.nonManifoldEdges, 0u);
    EXPECT_EQ(t.misorientedEdges, 0u);
    EXPECT_EQ(t.badVertexLinks, 0u);
    EXPECT_EQ(t.isolatedVertices, 0u);
    EXPECT_EQ(t.degenerateFaces, 0u);
    EXPECT_EQ(test::eulerCharacteristic(m, t), 2);
    EXPECT_GT(t.volume, 0.0);
}

}  // namespace

TEST(SyntheticHeightfieldTool, SharpDiscHasTheEdgeAngleOfItsSlopes) {
    const double s1 = std::tan(20.0 * kPi / 180), s2 = std::tan(12.0 * kPi / 180);
    const HeightfieldMesh h = buildHeightfieldTool(disc(s1, s2), {0.4});
    expectClosedManifold(h.mesh);
    ASSERT_FALSE(h.margin.empty());
    for (const EdgeAngleSample& s : h.margin) {
        EXPECT_NEAR(s.angleDeg, 32.0, 0.02);
        EXPECT_TRUE(s.sharp);
        EXPECT_TRUE(s.workingEdge);
        EXPECT_NEAR(s.position.head<2>().norm(), 10.0, 1e-3);
        EXPECT_NEAR(s.position.z(), 0.0, 1e-6);
        EXPECT_NEAR(s.tangent.norm(), 1.0, 1e-5);
        EXPECT_EQ(h.mesh.vertices.position(s.vertex), s.position);
    }
    // The centre is 10 mm from the margin: each face there is at H g(10 s / (15 H / 8)).
    auto profile = [](double H, double s, double d) {
        const double u = std::min(1.0, d * s / (15.0 / 8.0 * H));
        return H * (15 * u - 10 * u * u * u + 3 * std::pow(u, 5)) / 8.0;
    };
    const Aabb box = h.mesh.vertices.bounds();
    EXPECT_NEAR(box.max.z(), profile(2.0, s1, 10.0), 1e-3);
    EXPECT_NEAR(box.min.z(), -profile(1.5, s2, 10.0), 1e-3);
    EXPECT_LT(profile(1.5, s2, 10.0), 1.49);  // the bottom is too flat to reach its plateau
    // The volume of the solid of revolution of the profile, by quadrature, matches the mesh.
    double volume = 0.0;
    const int steps = 20000;
    for (int i = 0; i < steps; ++i) {
        const double r = 10.0 * (i + 0.5) / steps, d = 10.0 - r;
        const double h2 = profile(2.0, s1, d) + profile(1.5, s2, d);
        volume += 2 * kPi * r * h2 * 10.0 / steps;
    }
    EXPECT_NEAR(test::checkTopology(h.mesh).volume, volume, 0.01 * volume);
}

TEST(SyntheticHeightfieldTool, RoundedRimHasNoSharpEdge) {
    HeightfieldDesign d = disc(0.5, 0.5);
    for (SideProfile& s : d.sides) {
        s.rounded = s.frontRounded = 1.0;
        s.rimRadius = 2.0;
    }
    const HeightfieldMesh h = buildHeightfieldTool(d, {0.4});
    expectClosedManifold(h.mesh);
    for (const EdgeAngleSample& s : h.margin) {
        EXPECT_FLOAT_EQ(s.angleDeg, 180.0f);
        EXPECT_FALSE(s.sharp);
    }
    // The rim is dense: consecutive rings stay within the target edge in 3D, so the first ring
    // inside the margin is much closer than 0.4 mm in plan.
    double nearest = 1e9;
    for (std::size_t v = h.margin.size(); v < h.mesh.vertices.size(); ++v) {
        nearest = std::min(nearest, 10.0 - static_cast<double>(h.mesh.vertices.position(v).head<2>().norm()));
    }
    EXPECT_LT(nearest, 0.1);
}

TEST(SyntheticHeightfieldTool, OneRoundedFaceMeetsTheOtherAtRightAnglePlusItsSlope) {
    HeightfieldDesign d = disc(0.5, std::tan(30.0 * kPi / 180));
    d.sides[0].rounded = d.sides[0].frontRounded = 1.0;
    d.sides[0].rimRadius = 1.0;
    const HeightfieldMesh h = buildHeightfieldTool(d, {0.5});
    for (const EdgeAngleSample& s : h.margin) EXPECT_NEAR(s.angleDeg, 120.0, 0.02);
}

TEST(SyntheticHeightfieldTool, ScarsLabelTheirFacesAndThinTheTool) {
    HeightfieldDesign d = disc(0.4, 0.4);
    ScarBowl b;
    b.side = FaceSide::Top;
    b.centre = {6.0, 0.0};
    b.site = {10.0, 0.0};
    b.axis = {-1.0, 0.0};
    b.reach = 5.0;
    b.halfWidth = 3.0;
    b.depth = 0.6;
    d.scars.push_back(b);
    const HeightfieldMesh h = buildHeightfieldTool(d, {0.3});
    expectClosedManifold(h.mesh);
    std::size_t labelled = 0;
    for (std::size_t f = 0; f < h.mesh.triangles.size(); ++f) {
        const Eigen::Vector3d c = test::faceCentroid(h.mesh, f);
        const double u = (c.x() - 6.0) / 5.0, v = c.y() / 3.0;
        const bool inBowl = u * u + v * v < 1.0;
        if (h.mesh.faceLabels[f] == 1) {
            ++labelled;
            EXPECT_GT(c.z(), 0.0);  // a top scar
            EXPECT_LT(u * u + v * v, 1.1);
        } else if (c.z() > 0.05 && inBowl && u * u + v * v < 0.8) {
            ADD_FAILURE() << "face " << f << " inside the bowl is not labelled";
        }
    }
    EXPECT_GT(labelled, 100u);
    // At the bowl's centre the top keeps depth * H of its height above the mid-surface.
    double zAtCentre = -1.0;
    for (std::size_t v = 0; v < h.mesh.vertices.size(); ++v) {
        const Eigen::Vector3f p = h.mesh.vertices.position(v);
        if (p.z() > 0 && (p.head<2>() - Eigen::Vector2f(6.0f, 0.0f)).norm() < 0.2f) zAtCentre = p.z();
    }
    ASSERT_GT(zAtCentre, 0.0);
    EXPECT_LT(zAtCentre, 0.6 * 2.0 * 1.02);
    // The margin in the bowl is more acute than elsewhere: slope scaled by S there.
    double inScar = 1e9, outside = 0.0;
    for (const EdgeAngleSample& s : h.margin) {
        if (s.position.y() > -0.5f && s.position.y() < 0.5f && s.position.x() > 0) inScar = std::min(inScar, double(s.angleDeg));
        if (s.position.x() < 0) outside = std::max(outside, double(s.angleDeg));
    }
    EXPECT_LT(inScar, outside - 2.0);
}

TEST(SyntheticHeightfieldTool, FaceCapCoarsensOrRefuses) {
    const HeightfieldDesign d = disc(0.4, 0.4);
    HeightfieldOptions o;
    o.targetEdge = 0.05;
    o.maxFaces = 20000;
    const HeightfieldMesh h = buildHeightfieldTool(d, o);
    EXPECT_LE(h.mesh.triangles.size(), 20000u);
    EXPECT_GT(h.targetEdge, 0.05);
    o.coarsenToFit = false;
    EXPECT_THROW(buildHeightfieldTool(d, o), InvalidArgument);
}

TEST(SyntheticHeightfieldTool, RejectsBadDesigns) {
    HeightfieldDesign d = disc(0.4, 0.4);
    EXPECT_THROW(buildHeightfieldTool(d, {0.0}), InvalidArgument);
    d.sides[1].height = 0.0;
    EXPECT_THROW(buildHeightfieldTool(d, {0.5}), InvalidArgument);
    d = disc(0.4, 0.4);
    for (auto& p : d.outline) p.x() += 20.0;  // the origin is outside
    EXPECT_THROW(buildHeightfieldTool(d, {0.5}), InvalidArgument);
}
