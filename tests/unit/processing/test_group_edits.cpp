// The curator's corrections to the grouping (processing/group_edits.h), on sampled boards whose
// artifacts are known: two touching tools that the threshold made one group are split apart
// with a lasso around one of them, a tool cut in two is merged back, and excluded groups leave
// the grouping with their points counted as stray.
#include "processing/group_edits.h"

#include <gtest/gtest.h>

#include <map>

#include "base/error.h"
#include "unit/processing/board_fixture.h"

using namespace lithoscan;

namespace {

synth::BoardOptions options(int artifacts, int closePairs, double closeGap, std::uint64_t seed) {
    synth::BoardOptions bo;
    bo.artifacts = artifacts;
    bo.closePairs = closePairs;
    bo.closeGap = closeGap;
    bo.seed = seed;
    bo.targetEdge = 1.0;
    return bo;
}

// The artifacts of a group, with their point counts.
std::map<int, std::size_t> artifactsOf(const test::SampledBoard& b, const proc::Group& g) {
    std::map<int, std::size_t> count;
    for (auto i : g.points) ++count[b.artifact[i]];
    return count;
}

}  // namespace

TEST(GroupEdits, ALassoAroundOneOfTwoTouchingToolsSplitsThemApart) {
    const test::SampledBoard b = test::sampleBoard(options(6, 1, 0.3, 4), 0.5);
    const proc::GroupingResult r = proc::groupArtifacts(b.points);
    int touching = -1;
    for (const auto& g : r.groups)
        if (artifactsOf(b, g).size() == 2) touching = g.id;
    ASSERT_GE(touching, 0);
    const auto both = artifactsOf(b, r.groups[static_cast<std::size_t>(touching)]);
    const int second = std::prev(both.end())->first;
    // The lasso: the second tool's footprint, drawn a little wide (a curator's hand), but not
    // into the first (the gap is 0.3 mm: keep to the footprint itself).
    std::vector<Eigen::Vector2d> lasso(b.scene.artifacts[static_cast<std::size_t>(second)].footprint.begin(),
                                       b.scene.artifacts[static_cast<std::size_t>(second)].footprint.end());
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : lasso) c += p;
    c /= static_cast<double>(lasso.size());
    for (auto& p : lasso) p = c + (p - c) * 1.02;

    const proc::GroupingResult s = proc::splitGroup(r, b.points, touching, lasso);
    ASSERT_EQ(s.groups.size(), r.groups.size() + 1);
    const auto& out = s.groups[static_cast<std::size_t>(touching)];
    const auto& in = s.groups[static_cast<std::size_t>(touching) + 1];
    EXPECT_EQ(out.id, touching);
    EXPECT_EQ(in.id, touching + 1);
    EXPECT_EQ(out.points.size() + in.points.size(), r.groups[static_cast<std::size_t>(touching)].points.size());
    // Each part is (nearly all) one tool: the lasso follows the footprint, which the tool's
    // flanks may overhang by a little.
    const auto inArts = artifactsOf(b, in), outArts = artifactsOf(b, out);
    EXPECT_GT(static_cast<double>(inArts.at(second)) / static_cast<double>(in.points.size()), 0.97);
    EXPECT_GT(static_cast<double>(outArts.at(both.begin()->first)) / static_cast<double>(out.points.size()), 0.97);
    EXPECT_EQ(in.flags, 0u);
    EXPECT_EQ(out.flags, 0u);
    // The groups after it moved up by one and kept their points.
    for (std::size_t k = static_cast<std::size_t>(touching) + 1; k < r.groups.size(); ++k) {
        EXPECT_EQ(s.groups[k + 1].id, static_cast<int>(k + 1));
        EXPECT_EQ(s.groups[k + 1].points, r.groups[k].points);
    }
    // Bounds follow the points.
    for (auto i : in.points) EXPECT_TRUE(in.bounds.contains(b.points.position(i)));
}

TEST(GroupEdits, MergingTheTwoPartsOfOneToolGivesOneGroupWithAllItsPoints) {
    const test::SampledBoard b = test::sampleBoard(options(3, 0, 2.0, 8), 0.5);
    const proc::GroupingResult r = proc::groupArtifacts(b.points);
    ASSERT_EQ(r.groups.size(), 3u);
    // Split the first tool in two by a lasso over half of it, then merge the halves back.
    const auto& g0 = r.groups[0];
    const Eigen::Vector3d c = g0.centroid;
    const std::vector<Eigen::Vector2d> half = {{c.x(), c.y() - 200}, {c.x() + 200, c.y() - 200}, {c.x() + 200, c.y() + 200}, {c.x(), c.y() + 200}};
    const proc::GroupingResult s = proc::splitGroup(r, b.points, 0, half);
    ASSERT_EQ(s.groups.size(), 4u);
    const proc::GroupingResult m = proc::mergeGroups(s, b.points, {1, 0});
    ASSERT_EQ(m.groups.size(), 3u);
    EXPECT_EQ(m.groups[0].points, g0.points);  // sorted again, exactly the original set
    EXPECT_NEAR((m.groups[0].centroid - g0.centroid).norm(), 0.0, 1e-6);
    EXPECT_EQ(m.groups[1].points, r.groups[1].points);
    EXPECT_EQ(m.groups[2].id, 2);
}

TEST(GroupEdits, ExcludedGroupsLeaveAndCloseNeighboursFollowTheNewIds) {
    const test::SampledBoard b = test::sampleBoard(options(8, 2, 2.0, 11), 0.5);
    const proc::GroupingResult r = proc::groupArtifacts(b.points);
    ASSERT_GE(r.groups.size(), 4u);
    const proc::GroupingResult e = proc::excludeGroups(r, {0});
    ASSERT_EQ(e.groups.size(), r.groups.size() - 1);
    EXPECT_EQ(e.strayPoints, r.strayPoints + r.groups[0].points.size());
    for (std::size_t k = 0; k < e.groups.size(); ++k) {
        EXPECT_EQ(e.groups[k].id, static_cast<int>(k));
        EXPECT_EQ(e.groups[k].points, r.groups[k + 1].points);
        for (const auto& n : r.groups[k + 1].close) {
            const bool kept = std::any_of(e.groups[k].close.begin(), e.groups[k].close.end(),
                                          [&](const proc::CloseNeighbor& c) { return c.group == n.group - 1; });
            EXPECT_EQ(kept, n.group != 0) << "group " << k << " neighbour " << n.group;
        }
    }
}

TEST(GroupEdits, RefusesWhatCannotBeDone) {
    const test::SampledBoard b = test::sampleBoard(options(3, 0, 2.0, 8), 0.5);
    const proc::GroupingResult r = proc::groupArtifacts(b.points);
    EXPECT_THROW(proc::mergeGroups(r, b.points, {1}), InvalidArgument);
    EXPECT_THROW(proc::mergeGroups(r, b.points, {0, 9}), InvalidArgument);
    EXPECT_THROW(proc::excludeGroups(r, {-1}), InvalidArgument);
    const std::vector<Eigen::Vector2d> nowhere = {{-50, -50}, {-40, -50}, {-40, -40}};
    EXPECT_THROW(proc::splitGroup(r, b.points, 0, nowhere), InvalidArgument);
    const std::vector<Eigen::Vector2d> everything = {{-10, -10}, {2000, -10}, {2000, 2000}, {-10, 2000}};
    EXPECT_THROW(proc::splitGroup(r, b.points, 0, everything), InvalidArgument);
}

TEST(GroupEdits, InsidePolygonFollowsTheEvenOddRule) {
    // A U shape: the notch is outside.
    const std::vector<Eigen::Vector2d> u = {{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
    EXPECT_TRUE(proc::insidePolygon(u, 0.5, 2));
    EXPECT_TRUE(proc::insidePolygon(u, 2.5, 2));
    EXPECT_FALSE(proc::insidePolygon(u, 1.5, 2));
    EXPECT_TRUE(proc::insidePolygon(u, 1.5, 0.5));
    EXPECT_FALSE(proc::insidePolygon(u, 4, 1));
}
