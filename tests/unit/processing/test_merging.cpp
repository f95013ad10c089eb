// The paper's merging (seed paper III, Fig. 3): key set A, a point of another head joins when
// it is farther than the average spacing from the key set.
#include "processing/merging.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "geometry/knn_index.h"
#include "synthetic/head_sampler.h"
#include "synthetic/stone_tool.h"
#include "synthetic/tool_types.h"
#include "unit/processing/board_fixture.h"

using namespace lithoscan;

namespace {

double meanNnSpacing(const PointCloud& c) { return meanSpacing(KnnIndex(c).allNeighbors(1)); }

PointCloud headOnly(const PointCloud& c, Head h) {
    std::vector<std::uint32_t> idx;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (c.head(i) == h) idx.push_back(static_cast<std::uint32_t>(i));
    return c.select(idx);
}

}  // namespace

TEST(Merging, TheRuleOnAHandMadeCase) {
    PointCloud c;
    c.enableHeads();
    // Key set A: a row at 1 mm spacing; B: one point on top of a key point, one 3 mm away.
    for (int i = 0; i < 40; ++i) {
        c.addPoint({static_cast<float>(i), 0, 0});
        c.setHead(c.size() - 1, Head::A);
    }
    c.addPoint({5.1f, 0.05f, 0});
    c.setHead(c.size() - 1, Head::B);
    c.addPoint({5, 3, 0});
    c.setHead(c.size() - 1, Head::B);
    proc::MergeReport r;
    const PointCloud m = proc::mergeHeads(c, {}, &r);
    EXPECT_EQ(m.size(), 41u);
    EXPECT_NEAR(r.keySpacing, 1.0, 1e-6);
    EXPECT_EQ(r.before[1], 2u);
    EXPECT_EQ(r.after[1], 1u);
    EXPECT_EQ(m.head(40), Head::B);
    EXPECT_FLOAT_EQ(m.position(40).y(), 3.f);
}

TEST(Merging, NeedsHeads) {
    PointCloud c;
    c.addPoint({0, 0, 0});
    EXPECT_THROW(proc::mergeHeads(c), InvalidArgument);
}

TEST(Merging, ASparseKeyHeadHandsOverTheKeyRole) {
    PointCloud c;
    c.enableHeads();
    for (int i = 0; i < 100; ++i) {
        c.addPoint({static_cast<float>(i) * 0.5f, 0, 0});
        c.setHead(c.size() - 1, Head::C);
    }
    c.addPoint({0, 0, 10});
    c.setHead(c.size() - 1, Head::A);
    proc::MergeReport r;
    proc::mergeHeads(c, {}, &r);
    EXPECT_EQ(r.keyHead, Head::C);
    EXPECT_NEAR(r.keySpacing, 0.5, 1e-6);
}

// Done means: merged clouds have no double layers; their nearest-neighbour spacing matches a
// single head's within 10 %. Every tool type.
class MergingTools : public ::testing::TestWithParam<synth::ToolType> {};

TEST_P(MergingTools, NoDoubleLayersSpacingOfOneHead) {
    synth::ToolOptions to;
    to.type = GetParam();
    to.seed = 3;
    const synth::StoneTool tool = synth::makeStoneTool(to);
    const PointCloud heads = synth::sampleHeads(tool.mesh, test::residualHeadErrors(0.3, 5));
    proc::MergeReport r;
    const PointCloud merged = proc::mergeHeads(heads, {}, &r);
    const double single = meanNnSpacing(headOnly(heads, Head::A));
    const double both = meanNnSpacing(merged);
    const double ratio = both / single;
    RecordProperty("points_before", static_cast<int>(r.pointsBefore));
    RecordProperty("points_after", static_cast<int>(r.pointsAfter));
    std::printf("%s: %zu -> %zu points, spacing merged %.4f / head A %.4f = %.3f\n",
                synth::toolTypeName(GetParam()), r.pointsBefore, r.pointsAfter, both, single, ratio);
    EXPECT_GT(ratio, 0.9);
    EXPECT_LT(ratio, 1.1);
    EXPECT_LT(r.pointsAfter, r.pointsBefore);
    // Every head contributed where the key set did not see.
    EXPECT_GT(r.after[2] + r.after[3], r.before[2] / 2);
    // Against the unmerged cloud, the nearest-neighbour spacing would halve (a double layer).
    EXPECT_LT(meanNnSpacing(heads) / single, 0.85);
}

INSTANTIATE_TEST_SUITE_P(AllTypes, MergingTools, ::testing::ValuesIn(synth::allToolTypes().begin(), synth::allToolTypes().end()),
                         [](const auto& param) {
                             std::string n(synth::toolTypeName(param.param));
                             for (char& ch : n) if (ch == '-') ch = '_';
                             return n;
                         });

TEST(Merging, SameResultOnAnyNumberOfThreads) {
    synth::ToolOptions to;
    to.type = synth::ToolType::Scraper;
    const synth::StoneTool tool = synth::makeStoneTool(to);
    const PointCloud heads = synth::sampleHeads(tool.mesh, test::residualHeadErrors(0.4, 9));
    PointCloud one, many;
    {
        tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
        one = proc::mergeHeads(heads);
    }
    many = proc::mergeHeads(heads);
    ASSERT_EQ(one.size(), many.size());
    EXPECT_EQ(one.xs(), many.xs());
    EXPECT_EQ(one.heads(), many.heads());
}
