// The automatic layer decision (`--layers auto`, core/reconstruction/layer_slicing.h) on coarse
// scans: the gantry's 0.5 mm pitch gives merged clouds at about 0.45 mm, where a narrow blade is
// fewer than thirty spacings wide. Its margins must still be measured and found sharp, and a
// round-rimmed sherd must still go in one pass; each mesh must come out closed.
#include "reconstruction/reconstruction.h"

#include <gtest/gtest.h>

#include <ostream>
#include <stdexcept>

#include "mesh/mesh_stats.h"
#include "mesh/surface_distance.h"
#include "synthetic/board_scene.h"
#include "synthetic/scan_sampler.h"
#include "synthetic/stone_tool.h"
#include "synthetic/tool_types.h"

using namespace lithoscan;
using namespace lithoscan::recon;

namespace {

constexpr double kCoarseSpacing = 0.45;

struct Case {
    synth::ToolType type;
    double length;  // 0: the knife of the demo's board (lithoscan-cli demo, seed 1), 12.3 mm wide
    bool sharp;
};

synth::ToolOptions toolOf(const Case& c) {
    if (c.length > 0) return {.type = c.type, .seed = 1, .length = c.length};
    synth::BoardOptions board;
    board.artifacts = 6;
    board.seed = 1;
    board.closePairs = 1;
    for (const auto& a : synth::makeBoardScene(board).artifacts)
        if (a.tool.type == c.type) return a.tool;
    throw std::logic_error("the demo board has no such tool");
}

[[maybe_unused]] void PrintTo(const Case& c, std::ostream* os) { *os << synth::toolTypeName(c.type) << " " << c.length << " mm"; }

class CoarseScan : public ::testing::TestWithParam<Case> {};

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
    std::string name = synth::toolTypeName(info.param.type);
    for (char& c : name)
        if (c == '-') c = '_';
    return name;
}

}  // namespace

TEST_P(CoarseScan, LayersWhereTheMarginsAreSharp) {
    const Case c = GetParam();
    const synth::StoneTool truth = synth::makeStoneTool(toolOf(c));
    synth::SampleOptions sample;
    sample.spacing = kCoarseSpacing;
    sample.noise = 0.02;
    sample.seed = 1;
    const synth::SampledCloud scan = synth::sampleScan(truth.mesh, sample);

    ReconstructionReport report;
    const IndexedMesh mesh = reconstruct(scan.cloud, {}, &report);
    EXPECT_EQ(report.layersUsed, c.sharp) << "median margin angle " << report.medianMarginAngleDegrees << ", sharp ends "
                                          << report.sharpMarginFraction;
    const MeshStats s = computeMeshStats(mesh);
    EXPECT_EQ(s.boundaryLoops, 0u);
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    EXPECT_EQ(s.inconsistentEdges, 0u);
    const SurfaceComparison cmp = compareWithReference(mesh, SurfaceDistance(truth.mesh), 0.1f);
    EXPECT_LE(cmp.p95Distance, kCoarseSpacing);
}

// The demo board's knife (64 mm long, 12.3 mm wide) went in one pass, with its margin left
// open; the others keep their decisions of the 0.2 mm scans.
INSTANTIATE_TEST_SUITE_P(Tools, CoarseScan,
                         ::testing::Values(Case{synth::ToolType::Knife, 0, true}, Case{synth::ToolType::Arrowhead, 47, true},
                                           Case{synth::ToolType::Scraper, 52, true}, Case{synth::ToolType::Handaxe, 124, true},
                                           Case{synth::ToolType::Chopper, 121, false},
                                           Case{synth::ToolType::PotFragment, 88, false}),
                         caseName);
