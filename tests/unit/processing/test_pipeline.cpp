// The whole-board pipeline on a small synthetic board sampled per head: every artifact merged,
// registered, reconstructed and filled; meshes against the ground truth (the reconstruction
// issue's targets: p95 <= 1 spacing, max <= 3 spacings); one failing artifact does not stop the
// others; cancel stops.
#include "processing/pipeline.h"

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <mutex>
#include <stop_token>

#include "geometry/knn_index.h"
#include "mesh/surface_distance.h"
#include "synthetic/tool_types.h"
#include "unit/processing/board_fixture.h"

using namespace lithoscan;

namespace {

constexpr double kSpacing = 0.3;

test::SampledBoard smallBoard() {
    synth::BoardOptions bo;
    bo.artifacts = 6;
    bo.seed = 3;
    bo.maxLength = 70;
    return test::sampleBoard(bo, kSpacing);
}

}  // namespace

TEST(Pipeline, EveryArtifactMeetsTheTargets) {
    const test::SampledBoard b = smallBoard();
    const proc::GroupingResult groups = proc::groupArtifacts(b.points);
    ASSERT_EQ(groups.groups.size(), b.scene.artifacts.size());
    std::vector<proc::ArtifactOutput> outs;
    const proc::PipelineReport rep = proc::processGroups(b.points, groups, {}, [&](proc::ArtifactOutput& o) {
        outs.push_back({o.record, std::move(o.merged), std::move(o.mesh)});
    });
    EXPECT_EQ(rep.failed, 0u);
    ASSERT_EQ(outs.size(), b.scene.artifacts.size());
    for (std::size_t k = 0; k < outs.size(); ++k) {
        auto& o = outs[k];
        EXPECT_EQ(o.record.group, static_cast<int>(k));
        ASSERT_TRUE(o.record.ok) << o.record.error;
        // Which artifact: the majority of the group's points.
        std::map<int, std::size_t> count;
        for (auto i : groups.groups[k].points) ++count[b.artifact[i]];
        const int art = count.rbegin()->first;
        const synth::StoneTool truth = synth::posedArtifact(b.scene, static_cast<std::size_t>(art));
        // The mesh goes back to the board with the kept transform and lies on the truth.
        IndexedMesh mesh = std::move(o.mesh);
        proc::toBoardFrame(mesh.vertices, o.record.frame);
        const SurfaceDistance ref(truth.mesh);
        const SurfaceComparison cmp = compareWithReference(mesh, ref, 0.1);
        const double spacingRatio = meanSpacing(KnnIndex(o.merged).allNeighbors(1)) / o.record.merge.keySpacing;
        std::printf("group %zu (%s): %zu -> %zu points, spacing ratio %.3f, %zu triangles, holes %zu/%zu, p95 %.3f max %.3f mm, "
                    "%.2f s\n",
                    k, synth::toolTypeName(b.scene.artifacts[static_cast<std::size_t>(art)].tool.type), o.record.merge.pointsBefore,
                    o.record.merge.pointsAfter, spacingRatio, o.record.triangles, o.record.holesFilled, o.record.holesFound,
                    cmp.p95Distance, cmp.maxDistance, o.record.seconds.total());
        EXPECT_LE(cmp.p95Distance, kSpacing);
        EXPECT_LE(cmp.maxDistance, 3 * kSpacing);
        EXPECT_NEAR(spacingRatio, 1.0, 0.1);
        // The artifact frame: centroid at the origin, thickness along z.
        const proc::ArtifactFrame again = proc::artifactFrame(o.merged);
        EXPECT_LT(again.origin.norm(), 1e-3);
        EXPECT_LE(o.record.frame.extent.z(), o.record.frame.extent.y());
    }
}

TEST(Pipeline, AFailingArtifactIsReportedAndTheOthersGoOn) {
    const test::SampledBoard b = smallBoard();
    proc::GroupingResult groups = proc::groupArtifacts(b.points);
    groups.groups[2].points.resize(2);  // too few points for a frame
    std::vector<int> seen;
    const proc::PipelineReport rep = proc::processGroups(b.points, groups, {}, [&](proc::ArtifactOutput& o) {
        seen.push_back(o.record.group);
        if (o.record.group == 4) throw IoError("artifact-004.ply", "disk full");
    });
    EXPECT_EQ(rep.failed, 2u);
    ASSERT_EQ(rep.artifacts.size(), groups.groups.size());
    EXPECT_FALSE(rep.artifacts[2].ok);
    EXPECT_NE(rep.artifacts[2].error.find("registration"), std::string::npos) << rep.artifacts[2].error;
    EXPECT_FALSE(rep.artifacts[4].ok);
    EXPECT_NE(rep.artifacts[4].error.find("disk full"), std::string::npos);
    for (int g : {0, 1, 3, 5}) EXPECT_TRUE(rep.artifacts[static_cast<std::size_t>(g)].ok) << rep.artifacts[static_cast<std::size_t>(g)].error;
    EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

TEST(Pipeline, CancelStops) {
    const test::SampledBoard b = smallBoard();
    const proc::GroupingResult groups = proc::groupArtifacts(b.points);
    std::stop_source stop;
    int written = 0;
    const Progress p([](double, std::string_view) {}, stop.get_token());
    EXPECT_THROW(proc::processGroups(b.points, groups, {}, [&](proc::ArtifactOutput&) {
                     if (++written == 1) stop.request_stop();
                 }, p),
                 Cancelled);
    EXPECT_LT(written, static_cast<int>(groups.groups.size()));
}

TEST(Pipeline, CancelStopsTheArtifactsInFlightMidStage) {
    const test::SampledBoard b = smallBoard();
    const proc::GroupingResult groups = proc::groupArtifacts(b.points);
    std::stop_source stop;
    std::atomic<int> written{0}, reportsAfterStop{0};
    std::atomic<bool> firstFinished{false};
    proc::PipelineOptions o;
    // The stop comes while the first artifact is being reconstructed, from its own worker; had
    // its stages not heeded it, it would go on to report its end (1.0).
    o.onArtifactProgress = [&](int group, double fraction, std::string_view) {
        if (stop.stop_requested()) ++reportsAfterStop;
        if (group == 0 && fraction >= 1.0) firstFinished = true;
        if (group == 0 && fraction > 0.2) stop.request_stop();
    };
    const Progress p([](double, std::string_view) {}, stop.get_token());
    EXPECT_THROW(proc::processGroups(b.points, groups, o, [&](proc::ArtifactOutput&) { ++written; }, p), Cancelled);
    EXPECT_TRUE(stop.stop_requested());
    EXPECT_EQ(written.load(), 0);  // no artifact reached the sink after the cancel
    EXPECT_FALSE(firstFinished.load());
    std::printf("progress reports after the cancel: %d\n", reportsAfterStop.load());
}

TEST(Pipeline, OneArtifactCancelledAloneTheOthersGoOn) {
    const test::SampledBoard b = smallBoard();
    const proc::GroupingResult groups = proc::groupArtifacts(b.points);
    std::stop_source three;
    proc::PipelineOptions o;
    o.artifactStop = [&](int group) { return group == 3 ? three.get_token() : std::stop_token(); };
    std::mutex m;
    std::map<int, std::vector<double>> fractions;
    o.onArtifactProgress = [&](int group, double fraction, std::string_view) {
        if (group == 3 && fraction > 0.15) three.request_stop();
        std::lock_guard lock(m);
        fractions[group].push_back(fraction);
    };
    std::vector<int> seen;
    const proc::PipelineReport rep = proc::processGroups(b.points, groups, o, [&](proc::ArtifactOutput& a) { seen.push_back(a.record.group); });
    EXPECT_EQ(rep.failed, 1u);
    EXPECT_FALSE(rep.artifacts[3].ok);
    EXPECT_EQ(rep.artifacts[3].error, "cancelled");
    for (int g : {0, 1, 2, 4, 5}) EXPECT_TRUE(rep.artifacts[static_cast<std::size_t>(g)].ok) << rep.artifacts[static_cast<std::size_t>(g)].error;
    EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 4, 5}));  // the sink hears of the cancelled one too
    // Each finished artifact reported its stages, ending at 1.
    for (int g : {0, 1, 2, 4, 5}) {
        const auto& f = fractions[g];
        ASSERT_FALSE(f.empty()) << g;
        EXPECT_DOUBLE_EQ(f.back(), 1.0) << g;
        EXPECT_GT(f.size(), 3u) << g;
    }
}
