// Reconstruction of analytic shapes whose right answer is known exactly.
#include "reconstruction/reconstruction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "analytic_shapes.h"
#include "mesh/mesh_stats.h"

using namespace lithoscan;
using namespace lithoscan::recon;

namespace {

using test::fibonacciSphere;

}  // namespace

TEST(Reconstruct, SphereGivesAClosedOutwardMesh) {
    const PointCloud c = fibonacciSphere(20000, 10.f);
    ReconstructionReport report;
    const IndexedMesh m = reconstruct(c, {}, &report);
    const MeshStats s = computeMeshStats(m);
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    EXPECT_EQ(s.inconsistentEdges, 0u);
    EXPECT_EQ(s.degenerateFaces, 0u);
    EXPECT_EQ(s.boundaryEdges, 0u) << "loops " << s.boundaryLoops;
    ASSERT_TRUE(s.volume.has_value());
    EXPECT_NEAR(*s.volume, 4.0 / 3.0 * std::numbers::pi * 1000.0, 0.01 * 4188.0);
    EXPECT_FALSE(report.layersUsed);  // a sphere has no sharp margin
    EXPECT_EQ(m.triangles.size(), 2 * c.size() - 4);  // Euler: closed genus 0
}

namespace {

using test::lens;

// Faces whose normal is more than 90 degrees from the true normal at each of their vertices:
// the triangles that join the two sides of a blade. (A face on the rim itself, whose vertices
// lie on both sides, agrees with one of them and is not counted.)
std::size_t wrongTriangles(const IndexedMesh& m, const std::vector<Eigen::Vector3f>& truth) {
    std::size_t wrong = 0;
    for (const Triangle& t : m.triangles) {
        const Eigen::Vector3f n = (m.vertices.position(t[1]) - m.vertices.position(t[0]))
                                      .cross(m.vertices.position(t[2]) - m.vertices.position(t[0]));
        wrong += (n.dot(truth[t[0]]) < 0.f && n.dot(truth[t[1]]) < 0.f && n.dot(truth[t[2]]) < 0.f) ? 1 : 0;
    }
    return wrong;
}

}  // namespace

TEST(Reconstruct, NoisySphereStaysClosed) {
    PointCloud c = fibonacciSphere(20000, 10.f);
    std::mt19937 rng(7);
    std::normal_distribution<float> gauss(0.f, 0.025f);  // about 10% of the spacing
    for (std::size_t i = 0; i < c.size(); ++i) c.setPosition(i, c.position(i) * (1.f + gauss(rng) / 10.f));
    const IndexedMesh m = reconstruct(c);
    const MeshStats s = computeMeshStats(m);
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    EXPECT_EQ(s.inconsistentEdges, 0u);
    EXPECT_EQ(s.boundaryLoops, 0u);
    EXPECT_EQ(s.components, 1u);
}

TEST(Reconstruct, SphereWithAnUnscannedCapKeepsOneHole) {
    PointCloud full = fibonacciSphere(20000, 10.f);
    PointCloud c;
    for (std::size_t i = 0; i < full.size(); ++i)
        if (full.position(i).z() > -8.f) c.addPoint(full.position(i));
    const MeshStats s = computeMeshStats(reconstruct(c));
    EXPECT_EQ(s.boundaryLoops, 1u);
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    EXPECT_EQ(s.inconsistentEdges, 0u);
}

TEST(Reconstruct, SharpRimWithLayersHasNoTriangleAcrossTheBlade) {
    std::vector<Eigen::Vector3f> truth;
    const PointCloud c = lens(30.f, 20.f, 6000, truth, 0.005f);
    ReconstructionReport report;
    const IndexedMesh m = reconstruct(c, {}, &report);
    EXPECT_TRUE(report.layersUsed) << "median margin angle " << report.medianMarginAngleDegrees;
    EXPECT_EQ(wrongTriangles(m, truth), 0u);
    const MeshStats s = computeMeshStats(m);
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    EXPECT_EQ(s.inconsistentEdges, 0u);
    EXPECT_EQ(s.boundaryLoops, 0u);
}

TEST(Reconstruct, SharpRimWithoutLayersJoinsTheSides) {
    // The paper's observation (section VI): the original algorithm fails on sharp edges.
    std::vector<Eigen::Vector3f> truth;
    const PointCloud c = lens(30.f, 20.f, 6000, truth, 0.005f);
    ReconstructionOptions o;
    o.layers = LayerMode::Off;
    const IndexedMesh m = reconstruct(c, o);
    EXPECT_GT(wrongTriangles(m, truth), 0u);
}

TEST(Reconstruct, DegenerateInputsGiveClearErrors) {
    PointCloud two;
    two.addPoint({0, 0, 0});
    two.addPoint({1, 0, 0});
    EXPECT_THROW(reconstruct(two), InvalidArgument);
    PointCloud line;
    for (int i = 0; i < 100; ++i) line.addPoint({0.1f * i, 0, 0});
    EXPECT_THROW(reconstruct(line), InvalidArgument);
    PointCloud same;
    for (int i = 0; i < 50; ++i) same.addPoint({1, 2, 3});
    EXPECT_THROW(reconstruct(same), InvalidArgument);
}

TEST(Reconstruct, PlanarPatchIsAnOpenDisc) {
    PointCloud c;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> jitter(-0.03f, 0.03f);
    for (int i = 0; i < 60; ++i)
        for (int j = 0; j < 60; ++j) c.addPoint({0.2f * i + jitter(rng), 0.2f * j + jitter(rng), 0.f});
    const MeshStats s = computeMeshStats(reconstruct(c));
    EXPECT_EQ(s.boundaryLoops, 1u);
    EXPECT_EQ(s.components, 1u);
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    EXPECT_EQ(s.inconsistentEdges, 0u);
    EXPECT_NEAR(s.area, 11.8 * 11.8, 3.0);
}
