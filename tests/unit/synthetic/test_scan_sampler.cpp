// The simulated scan: blue-noise spacing, points on the surface within the noise, dropouts.
#include <cmath>
#include <unordered_map>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "base/error.h"
#include "mesh_checks.h"
#include "synthetic/scan_sampler.h"
#include "synthetic/stone_tool.h"

using namespace lithoscan;
using namespace lithoscan::synth;

namespace {

const StoneTool& arrowhead() {
    static const StoneTool tool = [] {
        ToolOptions o;
        o.type = ToolType::Arrowhead;
        o.seed = 4;
        o.length = 30.0;
        return makeStoneTool(o);
    }();
    return tool;
}

// Nearest-neighbour distance of every point, by a grid of the test's own.
std::vector<double> nearestNeighbours(const PointCloud& c, double cell) {
    std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
    auto key = [&](long x, long y, long z) { return (x * 73856093L) ^ (y * 19349663L) ^ (z * 83492791L); };
    auto coord = [&](float v) { return static_cast<long>(std::floor(v / cell)); };
    for (std::uint32_t i = 0; i < c.size(); ++i) {
        const Eigen::Vector3f p = c.position(i);
        grid[key(coord(p.x()), coord(p.y()), coord(p.z()))].push_back(i);
    }
    std::vector<double> nn(c.size(), 1e9);
    for (std::uint32_t i = 0; i < c.size(); ++i) {
        const Eigen::Vector3f p = c.position(i);
        for (long dx = -1; dx <= 1; ++dx)
            for (long dy = -1; dy <= 1; ++dy)
                for (long dz = -1; dz <= 1; ++dz) {
                    const auto it = grid.find(key(coord(p.x()) + dx, coord(p.y()) + dy, coord(p.z()) + dz));
                    if (it == grid.end()) continue;
                    for (std::uint32_t j : it->second) {
                        if (j != i) nn[i] = std::min(nn[i], static_cast<double>((c.position(j) - p).norm()));
                    }
                }
    }
    return nn;
}

double mean(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
}

}  // namespace

TEST(SyntheticScanSampler, SpacingIsLocallyUniform) {
    for (double spacing : {0.2, 0.5}) {
        SampleOptions o;
        o.spacing = spacing;
        const SampledCloud s = sampleScan(arrowhead().mesh, o);
        const std::vector<double> nn = nearestNeighbours(s.cloud, 3.0 * spacing);
        EXPECT_NEAR(mean(nn), spacing, 0.15 * spacing);
        const double radius = spacing / kSpacingOverRadius;
        for (double d : nn) ASSERT_GE(d, radius * (1.0 - 1e-5));  // no two points closer than the radius
        std::size_t far = 0;
        for (double d : nn) far += d > 2.0 * spacing ? 1 : 0;
        EXPECT_LT(far, nn.size() / 200);  // and no gaps
        // The count follows the area: a maximal random packing at this mean spacing holds about
        // one point per 1.45 spacing^2 (a hexagonal one would hold one per 0.87 spacing^2).
        double area = 0.0;
        for (std::size_t f = 0; f < arrowhead().mesh.triangles.size(); ++f) area += test::faceArea(arrowhead().mesh, f);
        const double perPoint = area / static_cast<double>(s.cloud.size());
        EXPECT_GT(perPoint, 1.2 * spacing * spacing);
        EXPECT_LT(perPoint, 1.7 * spacing * spacing);
    }
}

TEST(SyntheticScanSampler, PointsLieOnTheirSourceFacesWithTrueNormals) {
    SampleOptions o;
    o.spacing = 0.3;
    const SampledCloud s = sampleScan(arrowhead().mesh, o);
    const IndexedMesh& m = arrowhead().mesh;
    ASSERT_EQ(s.sourceFace.size(), s.cloud.size());
    ASSERT_TRUE(s.cloud.hasNormals());
    for (std::size_t i = 0; i < s.cloud.size(); ++i) {
        const std::uint32_t f = s.sourceFace[i];
        ASSERT_LT(f, m.triangles.size());
        const Eigen::Vector3d n = test::faceNormal(m, f).normalized();
        EXPECT_NEAR((s.cloud.normal(i).cast<double>() - n).norm(), 0.0, 1e-5);
        const Eigen::Vector3d a = m.vertices.position(m.triangles[f][0]).cast<double>();
        const Eigen::Vector3d b = m.vertices.position(m.triangles[f][1]).cast<double>();
        const Eigen::Vector3d c = m.vertices.position(m.triangles[f][2]).cast<double>();
        const Eigen::Vector3d p = s.cloud.position(i).cast<double>();
        EXPECT_NEAR(n.dot(p - a), 0.0, 1e-4);
        // Inside the triangle: barycentric coordinates non-negative.
        const double total = (b - a).cross(c - a).dot(n);
        EXPECT_GE((b - p).cross(c - p).dot(n) / total, -1e-4);
        EXPECT_GE((c - p).cross(a - p).dot(n) / total, -1e-4);
        EXPECT_GE((a - p).cross(b - p).dot(n) / total, -1e-4);
    }
}

TEST(SyntheticScanSampler, NoiseIsGaussianAlongTheNormal) {
    SampleOptions o;
    o.spacing = 0.3;
    o.noise = 0.05;
    const SampledCloud s = sampleScan(arrowhead().mesh, o);
    const IndexedMesh& m = arrowhead().mesh;
    double sum = 0.0, sum2 = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < s.cloud.size(); ++i) {
        const std::uint32_t f = s.sourceFace[i];
        const Eigen::Vector3d n = test::faceNormal(m, f).normalized();
        const double d = n.dot(s.cloud.position(i).cast<double>() - m.vertices.position(m.triangles[f][0]).cast<double>());
        sum += d;
        sum2 += d * d;
        worst = std::max(worst, std::abs(d));
    }
    const double n = static_cast<double>(s.cloud.size());
    EXPECT_NEAR(sum / n, 0.0, 0.003);
    EXPECT_NEAR(std::sqrt(sum2 / n), 0.05, 0.004);
    EXPECT_LT(worst, 6 * 0.05);
}

TEST(SyntheticScanSampler, DropoutRemovesTheRequestedFraction) {
    SampleOptions o;
    o.spacing = 0.3;
    const std::size_t full = sampleScan(arrowhead().mesh, o).cloud.size();
    o.dropout = 0.3;
    const SampledCloud single = sampleScan(arrowhead().mesh, o);
    EXPECT_EQ(single.cloud.size() + single.droppedPoints, full);
    EXPECT_NEAR(static_cast<double>(single.droppedPoints) / static_cast<double>(full), 0.3, 0.02);
    o.dropout = 0.2;
    o.dropoutRadius = 1.5;
    const SampledCloud patches = sampleScan(arrowhead().mesh, o);
    EXPECT_EQ(patches.cloud.size() + patches.droppedPoints, full);
    const double fraction = static_cast<double>(patches.droppedPoints) / static_cast<double>(full);
    EXPECT_GE(fraction, 0.2);
    EXPECT_LT(fraction, 0.25);  // at most one patch too many
    // Patches leave holes: some surviving points now have empty space of the patch's size
    // around them on one side, which shows as a grid cell of 2 mm that lost all its points.
    std::size_t emptied = 0;
    {
        auto cells = [](const PointCloud& c) {
            std::unordered_map<std::int64_t, int> n;
            for (std::size_t i = 0; i < c.size(); ++i) {
                const Eigen::Vector3f p = c.position(i) / 2.0f;
                n[(static_cast<std::int64_t>(std::floor(p.x())) * 73856093L) ^
                  (static_cast<std::int64_t>(std::floor(p.y())) * 19349663L) ^
                  (static_cast<std::int64_t>(std::floor(p.z())) * 83492791L)]++;
            }
            return n;
        };
        o.dropout = 0.0;
        const auto before = cells(sampleScan(arrowhead().mesh, o).cloud), after = cells(patches.cloud);
        for (const auto& [k, count] : before) emptied += (count >= 8 && !after.count(k)) ? 1 : 0;
    }
    EXPECT_GT(emptied, 5u);
}

TEST(SyntheticScanSampler, DeterministicPerSeed) {
    SampleOptions o;
    o.spacing = 0.4;
    o.noise = 0.02;
    o.dropout = 0.1;
    const SampledCloud a = sampleScan(arrowhead().mesh, o), b = sampleScan(arrowhead().mesh, o);
    EXPECT_EQ(a.cloud.xs(), b.cloud.xs());
    EXPECT_EQ(a.cloud.zs(), b.cloud.zs());
    EXPECT_EQ(a.sourceFace, b.sourceFace);
    {
        const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        const SampledCloud serial = sampleScan(arrowhead().mesh, o);
        EXPECT_EQ(serial.cloud.xs(), a.cloud.xs());
        EXPECT_EQ(serial.sourceFace, a.sourceFace);
    }
    o.seed = 2;
    const SampledCloud c = sampleScan(arrowhead().mesh, o);
    EXPECT_NE(a.cloud.xs(), c.cloud.xs());
}

TEST(SyntheticScanSampler, LabelsThroughSourceFacesFollowArea) {
    SampleOptions o;
    o.spacing = 0.25;
    const SampledCloud s = sampleScan(arrowhead().mesh, o);
    const IndexedMesh& m = arrowhead().mesh;
    double scarArea = 0.0, area = 0.0;
    for (std::size_t f = 0; f < m.triangles.size(); ++f) {
        area += test::faceArea(m, f);
        if (m.faceLabels[f] > 0) scarArea += test::faceArea(m, f);
    }
    std::size_t scarPoints = 0;
    for (std::uint32_t f : s.sourceFace) scarPoints += m.faceLabels[f] > 0 ? 1 : 0;
    EXPECT_NEAR(static_cast<double>(scarPoints) / static_cast<double>(s.cloud.size()), scarArea / area, 0.02);
}

TEST(SyntheticScanSampler, RejectsBadOptions) {
    SampleOptions o;
    o.spacing = 0.0;
    EXPECT_THROW(sampleScan(arrowhead().mesh, o), InvalidArgument);
    o.spacing = 0.2;
    o.noise = -1.0;
    EXPECT_THROW(sampleScan(arrowhead().mesh, o), InvalidArgument);
    o.noise = 0.0;
    o.dropout = 1.0;
    EXPECT_THROW(sampleScan(arrowhead().mesh, o), InvalidArgument);
    o.dropout = 0.0;
    EXPECT_THROW(sampleScan(IndexedMesh{}, o), InvalidArgument);
}
