// Inputs that break the method's assumptions (issue 3): duplicates, density that changes
// across the surface, points strewn at random (no scan lines), noise of half the spacing, and a
// handful of points. Each gives a usable mesh (manifold, consistently oriented, near the true
// surface) or a clear error, never a crash or a hang.
#include "reconstruction/reconstruction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "analytic_shapes.h"
#include "base/error.h"
#include "mesh/mesh_stats.h"
#include "mesh/surface_distance.h"
#include "synthetic/scan_sampler.h"
#include "synthetic/stone_tool.h"

using namespace lithoscan;
using namespace lithoscan::recon;

namespace {

constexpr float kRadius = 10.f;
constexpr double kSphereArea = 4.0 * std::numbers::pi * kRadius * kRadius;

// Largest distance of a mesh vertex from the sphere's surface.
float farthestFromSphere(const IndexedMesh& m) {
    float worst = 0.f;
    for (const Triangle& t : m.triangles)
        for (std::uint32_t v : t) worst = std::max(worst, std::abs(m.vertices.position(v).norm() - kRadius));
    return worst;
}

// Manifold, consistent, and covering at least `minAreaFraction` of the sphere (noise makes the
// surface rougher, hence larger, so only the lower bound).
void expectUsable(const IndexedMesh& m, double minAreaFraction) {
    const MeshStats s = computeMeshStats(m);
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    EXPECT_EQ(s.inconsistentEdges, 0u);
    EXPECT_EQ(s.degenerateFaces, 0u);
    EXPECT_GE(s.area, minAreaFraction * kSphereArea) << "loops " << s.boundaryLoops;
}

}  // namespace

TEST(ReconstructHardInputs, DuplicatesAreMergedAndTheSphereStaysClosed) {
    // Every fifth point twice, every seventh a third time within a thousandth of the spacing:
    // overlapping scans deliver such points.
    const PointCloud base = test::fibonacciSphere(20000, kRadius);
    PointCloud c;
    std::size_t extra = 0;
    for (std::size_t i = 0; i < base.size(); ++i) {
        c.addPoint(base.position(i));
        if (i % 5 == 0) {
            c.addPoint(base.position(i));
            ++extra;
        }
        if (i % 7 == 0) {
            c.addPoint(base.position(i) + Eigen::Vector3f(1e-4f, 0.f, 0.f));
            ++extra;
        }
    }
    ReconstructionReport report;
    const IndexedMesh m = reconstruct(c, {}, &report);
    EXPECT_EQ(report.duplicatePoints, extra);
    EXPECT_EQ(m.vertices.size(), base.size());
    const MeshStats s = computeMeshStats(m);
    EXPECT_EQ(s.boundaryEdges, 0u) << "loops " << s.boundaryLoops;
    EXPECT_EQ(s.isolatedVertices, 0u);
    expectUsable(m, 0.99);
}

TEST(ReconstructHardInputs, DensityThatHalvesAcrossTheToolGivesAClosedSurface) {
    // One half of each tool scanned at 0.2 mm, the other at 0.4 mm (a quarter of the density),
    // as where one head saw a face from farther away or obliquely.
    for (const synth::ToolType type : {synth::ToolType::PotFragment, synth::ToolType::Knife}) {
        synth::ToolOptions tool;
        tool.type = type;
        tool.seed = 1;
        tool.length = type == synth::ToolType::Knife ? 60 : 50;
        const synth::StoneTool truth = synth::makeStoneTool(tool);
        const synth::SampledCloud fine = synth::sampleScan(truth.mesh, {.spacing = 0.2, .noise = 0.02, .seed = 1});
        const synth::SampledCloud coarse = synth::sampleScan(truth.mesh, {.spacing = 0.4, .noise = 0.02, .seed = 2});
        PointCloud c;
        for (std::size_t i = 0; i < fine.cloud.size(); ++i)
            if (fine.cloud.position(i).x() < 0.f) c.addPoint(fine.cloud.position(i));
        for (std::size_t i = 0; i < coarse.cloud.size(); ++i)
            if (coarse.cloud.position(i).x() >= 0.f) c.addPoint(coarse.cloud.position(i));
        const IndexedMesh m = reconstruct(c);
        const MeshStats s = computeMeshStats(m);
        EXPECT_EQ(s.boundaryLoops, 0u) << synth::toolTypeName(type);
        EXPECT_EQ(s.nonManifoldEdges, 0u) << synth::toolTypeName(type);
        EXPECT_EQ(s.inconsistentEdges, 0u) << synth::toolTypeName(type);
        EXPECT_EQ(s.components, 1u) << synth::toolTypeName(type);
        const SurfaceComparison cmp = compareWithReference(m, SurfaceDistance(truth.mesh), 0.1f);
        EXPECT_LE(cmp.p95Distance, 0.2) << synth::toolTypeName(type);
        EXPECT_LE(cmp.wrongTriangles, 3u) << synth::toolTypeName(type);
    }
}

TEST(ReconstructHardInputs, PointsStrewnAtRandomCloseAtTheDefaults) {
    // Points at random on the sphere (no scan lines, so close pairs beside wide voids: the
    // distance to the 6th neighbour is 2.4 times the nearest's, against 1.7 in scans). Before
    // issue 17 the voids wider than the sphere of influence stayed open at the default mu and
    // only mu 4.5 closed it; the spacing from the 8th neighbour and the proven rings close it
    // at the defaults, and a wider sphere still does.
    const PointCloud lattice = test::fibonacciSphere(40000, kRadius);
    std::mt19937 rng(5);
    PointCloud c;
    for (std::size_t i = 0; i < lattice.size(); ++i)
        if (rng() % 4 == 0) c.addPoint(lattice.position(i));
    const IndexedMesh m = reconstruct(c);
    expectUsable(m, 0.99);
    EXPECT_EQ(computeMeshStats(m).boundaryLoops, 0u);
    ReconstructionOptions wide;
    wide.mu = 4.5f;
    const IndexedMesh w = reconstruct(c, wide);
    expectUsable(w, 0.99);
    EXPECT_EQ(computeMeshStats(w).boundaryLoops, 0u);
}

TEST(ReconstructHardInputs, NoiseOfHalfTheSpacingStaysManifoldAndNearTheSurface) {
    // 20,000 points on r = 10 mm: a spacing of about 0.25 mm; noise sigma 0.125 mm.
    PointCloud c = test::fibonacciSphere(20000, kRadius);
    std::mt19937 rng(11);
    std::normal_distribution<float> gauss(0.f, 0.125f);
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Eigen::Vector3f p = c.position(i);
        c.setPosition(i, p + gauss(rng) * p.normalized());
    }
    const IndexedMesh m = reconstruct(c);
    expectUsable(m, 0.95);
    const MeshStats s = computeMeshStats(m);
    EXPECT_EQ(s.components, 1u);
    EXPECT_LT(farthestFromSphere(m), 5 * 0.125f);  // vertices are input points
    std::printf("noise of half the spacing: %zu loops, %zu boundary edges, area %.1f of %.1f mm2, %zu points left out\n",
                s.boundaryLoops, s.boundaryEdges, s.area, kSphereArea, s.isolatedVertices);
}

TEST(ReconstructHardInputs, AHandfulOfPointsGivesAFewFacesOrAClearError) {
    // Four to twelve points: either a small manifold mesh or InvalidArgument saying why.
    for (std::size_t n : {4u, 5u, 8u, 12u}) {
        const PointCloud c = test::fibonacciSphere(n, kRadius);
        try {
            const IndexedMesh m = reconstruct(c);
            const MeshStats s = computeMeshStats(m);
            EXPECT_GT(m.triangles.size(), 0u) << n;
            EXPECT_EQ(s.nonManifoldEdges, 0u) << n;
            EXPECT_EQ(s.inconsistentEdges, 0u) << n;
            std::printf("%zu points: %zu faces\n", n, m.triangles.size());
        } catch (const InvalidArgument& e) {
            EXPECT_NE(std::string(e.what()).find("points"), std::string::npos) << n << ": " << e.what();
            std::printf("%zu points: %s\n", n, e.what());
        }
    }
}
