// makeStoneTool: every kind and several seeds give closed, manifold, outward, fully labelled
// meshes, deterministically, at the size asked for.
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "base/error.h"
#include "mesh_checks.h"
#include "synthetic/stone_tool.h"

using namespace lithoscan;
using namespace lithoscan::synth;

namespace {

struct Case {
    ToolType type;
    std::uint64_t seed;
    double edge;  // 0: automatic
};

std::string name(const Case& c) {
    return std::string(toolTypeName(c.type)) + " seed " + std::to_string(c.seed) + " edge " + std::to_string(c.edge);
}

std::vector<Case> cases() {
    std::vector<Case> all;
    for (ToolType t : allToolTypes()) {
        all.push_back({t, 1, 0.0});
        for (std::uint64_t seed = 2; seed <= 6; ++seed) all.push_back({t, seed, 1.0});
    }
    return all;
}

}  // namespace

TEST(SyntheticStoneTool, EveryTypeIsClosedManifoldOutwardAndLabelled) {
    for (const Case& c : cases()) {
        SCOPED_TRACE(name(c));
        ToolOptions o;
        o.type = c.type;
        o.seed = c.seed;
        o.targetEdge = c.edge;
        const StoneTool tool = makeStoneTool(o);
        const IndexedMesh& m = tool.mesh;
        const test::Topology t = test::checkTopology(m);
        EXPECT_EQ(t.boundaryEdges, 0u);      // watertight
        EXPECT_EQ(t.nonManifoldEdges, 0u);   // every edge in exactly two faces
        EXPECT_EQ(t.misorientedEdges, 0u);   // each edge used once in each direction
        EXPECT_EQ(t.badVertexLinks, 0u);     // vertex links are single fans
        EXPECT_EQ(t.isolatedVertices, 0u);
        EXPECT_EQ(t.degenerateFaces, 0u);
        EXPECT_EQ(test::eulerCharacteristic(m, t), 2);  // a sphere
        EXPECT_GT(t.volume, 0.0);                       // oriented outward
        // Fully labelled, with labels 0..N and every scar present.
        ASSERT_EQ(m.faceLabels.size(), m.triangles.size());
        std::set<std::int32_t> labels(m.faceLabels.begin(), m.faceLabels.end());
        EXPECT_GE(*labels.begin(), 0);
        EXPECT_LE(*labels.rbegin(), tool.scarCount());
        for (int s = 1; s <= tool.scarCount(); ++s) EXPECT_TRUE(labels.count(s)) << "scar " << s;
        for (std::size_t i = 0; i < tool.scars.size(); ++i) EXPECT_EQ(tool.scars[i].label, static_cast<int>(i + 1));
        // Margin samples are distinct mesh vertices, one per margin vertex.
        std::set<std::uint32_t> vertices;
        for (const EdgeAngleSample& s : tool.margin) {
            vertices.insert(s.vertex);
            ASSERT_LT(s.vertex, m.vertices.size());
            EXPECT_EQ(m.vertices.position(s.vertex), s.position);
        }
        EXPECT_EQ(vertices.size(), tool.margin.size());
        EXPECT_GT(tool.margin.size(), 24u);
        // Sizes: extents of the mesh, the length the one asked for (drawn from the type's range).
        const Aabb box = m.vertices.bounds();
        EXPECT_NEAR(tool.length, box.size().x(), 1e-4);
        EXPECT_NEAR(tool.length, defaultToolLength(c.type, c.seed), 0.01 * tool.length);
        EXPECT_GT(tool.width, 0.1 * tool.length);
        EXPECT_LE(tool.width, 1.05 * tool.length);
        EXPECT_GT(tool.thickness, 0.02 * tool.length);
        EXPECT_LT(tool.thickness, tool.width);
    }
}

TEST(SyntheticStoneTool, SameSeedSameToolOtherSeedOtherTool) {
    for (ToolType t : allToolTypes()) {
        SCOPED_TRACE(toolTypeName(t));
        ToolOptions o;
        o.type = t;
        o.seed = 11;
        o.targetEdge = 1.0;
        const StoneTool a = makeStoneTool(o), b = makeStoneTool(o);
        ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
        EXPECT_EQ(a.mesh.vertices.xs(), b.mesh.vertices.xs());
        EXPECT_EQ(a.mesh.vertices.zs(), b.mesh.vertices.zs());
        EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
        EXPECT_EQ(a.mesh.faceLabels, b.mesh.faceLabels);
        o.seed = 12;
        const StoneTool c = makeStoneTool(o);
        EXPECT_TRUE(c.mesh.vertices.size() != a.mesh.vertices.size() || c.mesh.vertices.xs() != a.mesh.vertices.xs());
    }
}

TEST(SyntheticStoneTool, ResultDoesNotDependOnTheThreadCount) {
    ToolOptions o;
    o.type = ToolType::Handaxe;
    o.seed = 17;
    o.targetEdge = 0.8;
    const StoneTool parallel = makeStoneTool(o);
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const StoneTool serial = makeStoneTool(o);
    EXPECT_EQ(parallel.mesh.vertices.xs(), serial.mesh.vertices.xs());
    EXPECT_EQ(parallel.mesh.vertices.zs(), serial.mesh.vertices.zs());
    EXPECT_EQ(parallel.mesh.triangles, serial.mesh.triangles);
    EXPECT_EQ(parallel.mesh.faceLabels, serial.mesh.faceLabels);
}

TEST(SyntheticStoneTool, ShapeDoesNotDependOnResolution) {
    for (ToolType t : allToolTypes()) {
        SCOPED_TRACE(toolTypeName(t));
        ToolOptions o;
        o.type = t;
        o.seed = 5;
        o.length = 60.0;
        o.targetEdge = 0.5;
        const StoneTool fine = makeStoneTool(o);
        o.targetEdge = 1.5;
        const StoneTool coarse = makeStoneTool(o);
        EXPECT_NEAR(coarse.length, fine.length, 0.01 * fine.length);
        EXPECT_NEAR(coarse.width, fine.width, 0.01 * fine.width);
        EXPECT_NEAR(coarse.thickness, fine.thickness, 0.03 * fine.thickness);
        const double vf = test::checkTopology(fine.mesh).volume, vc = test::checkTopology(coarse.mesh).volume;
        EXPECT_NEAR(vc, vf, 0.03 * vf);
        EXPECT_EQ(coarse.scars.size() > 0, fine.scars.size() > 0);
        EXPECT_GT(fine.mesh.triangles.size(), 4 * coarse.mesh.triangles.size());
    }
}

TEST(SyntheticStoneTool, LengthIsTheOneAskedFor) {
    for (double length : {15.0, 42.0, 150.0}) {
        ToolOptions o;
        o.type = ToolType::Handaxe;
        o.seed = 3;
        o.length = length;
        const StoneTool tool = makeStoneTool(o);
        EXPECT_NEAR(tool.length, length, 0.005 * length) << length;
    }
}

TEST(SyntheticStoneTool, AutomaticResolutionIsCappedForLargeTools) {
    ToolOptions o;
    o.type = ToolType::Chopper;
    o.seed = 2;
    o.length = 150.0;
    const StoneTool big = makeStoneTool(o);
    EXPECT_LE(big.mesh.triangles.size(), 200000u);
    EXPECT_GT(big.mesh.triangles.size(), 100000u);
    EXPECT_GT(big.targetEdge, 0.5);
    o.maxFaces = 20000;
    EXPECT_LE(makeStoneTool(o).mesh.triangles.size(), 20000u);
    o.length = 20.0;
    o.maxFaces = 200000;
    EXPECT_NEAR(makeStoneTool(o).targetEdge, 0.4, 1e-12);  // small tools: length / 50
}

TEST(SyntheticStoneTool, FlatToolsDoNotFoldOver) {
    // With a flat mid-surface every top face must face up and project counter-clockwise, every
    // bottom face down: then neither face of the tool folds over or crosses the other.
    for (ToolType t : {ToolType::Arrowhead, ToolType::Chopper, ToolType::Handaxe}) {
        ToolOptions o;
        o.type = t;
        o.seed = 8;
        o.targetEdge = 0.7;
        const StoneTool tool = makeStoneTool(o);
        for (std::size_t f = 0; f < tool.mesh.triangles.size(); ++f) {
            const double z = test::faceCentroid(tool.mesh, f).z();
            const double nz = test::faceNormal(tool.mesh, f).z();
            if (z > 0) {
                ASSERT_GT(nz, 0.0) << toolTypeName(t) << " face " << f;
            }
            if (z < 0) {
                ASSERT_LT(nz, 0.0) << toolTypeName(t) << " face " << f;
            }
        }
    }
}

TEST(SyntheticStoneTool, RejectsBadOptions) {
    ToolOptions o;
    o.length = 10.0;
    EXPECT_THROW(makeStoneTool(o), InvalidArgument);
    o.length = 151.0;
    EXPECT_THROW(makeStoneTool(o), InvalidArgument);
    o.length = 30.0;
    o.targetEdge = -1.0;
    EXPECT_THROW(makeStoneTool(o), InvalidArgument);
    o.targetEdge = 0.001;
    EXPECT_THROW(makeStoneTool(o), InvalidArgument);
}
