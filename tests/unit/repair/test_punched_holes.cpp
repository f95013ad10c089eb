// Hole filling on meshes with 50-150 punched holes of varied size and ragged borders (issue 17):
// the synthetic tools at several resolutions, as made and re-triangulated unevenly as a mesh
// made elsewhere is (synthetic/punched_holes.h). Every hole is closed, no new face is
// degenerate (no area against its edges), and the patches add no non-manifold or inconsistent
// edge.
#include <gtest/gtest.h>

#include <iostream>
#include <ostream>

#include "mesh/mesh_stats.h"
#include "repair/fill_holes.h"
#include "repair/hole_detection.h"
#include "synthetic/punched_holes.h"
#include "synthetic/stone_tool.h"

using namespace lithoscan;
using namespace lithoscan::repair;

namespace {

struct Case {
    synth::ToolType type;
    double length, edge;
    bool irregular;
    std::size_t holes;
    std::uint64_t seed;
};

std::ostream& operator<<(std::ostream& os, const Case& c) {
    return os << synth::toolTypeName(c.type) << " " << c.length << " mm at " << c.edge << " mm" << (c.irregular ? ", uneven" : "")
              << ", " << c.holes << " holes, seed " << c.seed;
}

IndexedMesh toolMesh(const Case& c) {
    synth::ToolOptions to;
    to.type = c.type;
    to.length = c.length;
    to.targetEdge = c.edge;
    to.seed = c.seed;
    to.maxFaces = 100000000;
    IndexedMesh m = synth::makeStoneTool(to).mesh;
    if (c.irregular) {
        synth::IrregularOptions io;
        io.seed = c.seed;
        m = synth::makeIrregular(m, io);
    }
    return m;
}

// New faces with no area against their edges (mesh_stats' test).
std::size_t degenerateNewFaces(const IndexedMesh& m, std::size_t firstNew) {
    IndexedMesh added;
    added.vertices = m.vertices.clone();
    added.triangles.assign(m.triangles.begin() + static_cast<std::ptrdiff_t>(firstNew), m.triangles.end());
    return computeMeshStats(added).degenerateFaces;
}

class PunchedHoles : public ::testing::TestWithParam<Case> {};

TEST_P(PunchedHoles, EveryHoleIsClosedWithoutADegenerateFace) {
    const Case c = GetParam();
    const IndexedMesh closed = toolMesh(c);
    ASSERT_EQ(computeMeshStats(closed).boundaryLoops, 0u);
    synth::PunchOptions po;
    po.holes = c.holes;
    po.seed = c.seed;
    synth::PunchedMesh punched = synth::punchHoles(closed, po);
    ASSERT_EQ(punched.holeFaces.size(), c.holes) << c;
    ASSERT_EQ(findHoles(punched.mesh).size(), c.holes) << c;
    const MeshStats before = computeMeshStats(punched.mesh);
    ASSERT_EQ(before.degenerateFaces, 0u);
    const std::size_t firstNew = punched.mesh.triangles.size();
    const HoleFillingReport r = fillHoles(punched.mesh);
    const MeshStats after = computeMeshStats(punched.mesh);
    const std::size_t degenerate = degenerateNewFaces(punched.mesh, firstNew);
    std::cout << c << ": " << r.holesFound << " holes, " << r.holesFilled << " closed, " << r.holesLeftOpen << " open ("
              << r.holesGivenUp << " given up), " << r.newPoints << " new points, " << r.newTriangles << " new faces, "
              << degenerate << " degenerate; open loops " << after.boundaryLoops << ", non-manifold " << after.nonManifoldEdges
              << ", inconsistent " << after.inconsistentEdges << "\n";
    for (const auto& o : r.leftOpen) std::cout << "  open: " << o.edges << " edges: " << o.reason << "\n";
    EXPECT_EQ(r.holesFound, c.holes);
    EXPECT_EQ(r.holesFilled, c.holes);
    EXPECT_EQ(r.holesLeftOpen, 0u);
    EXPECT_EQ(degenerate, 0u);
    EXPECT_EQ(after.boundaryLoops, 0u);
    EXPECT_EQ(after.nonManifoldEdges, before.nonManifoldEdges);
    EXPECT_EQ(after.inconsistentEdges, before.inconsistentEdges);
}

INSTANTIATE_TEST_SUITE_P(
    Tools, PunchedHoles,
    ::testing::Values(Case{synth::ToolType::Handaxe, 60, 1.0, false, 60, 1}, Case{synth::ToolType::Handaxe, 60, 0.5, true, 120, 2},
                      Case{synth::ToolType::Arrowhead, 45, 0.6, false, 80, 3}, Case{synth::ToolType::Arrowhead, 45, 0.4, true, 100, 4},
                      Case{synth::ToolType::Knife, 90, 0.8, true, 150, 5}, Case{synth::ToolType::Knife, 90, 1.5, false, 50, 6},
                      Case{synth::ToolType::Scraper, 60, 0.5, true, 106, 7}, Case{synth::ToolType::Chopper, 100, 1.2, true, 90, 8},
                      Case{synth::ToolType::PotFragment, 80, 0.8, true, 130, 9}));

}  // namespace
