// Grouping on the glass board (seed paper III): boards of up to 50 synthetic artifacts of all
// types, some laid 2 mm apart, sampled per head; every artifact must come out exactly once, the
// close pairs flagged, glass and stray points rejected.
#include "processing/grouping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include <tbb/global_control.h>

#include "unit/processing/board_fixture.h"

using namespace lithoscan;

namespace {

synth::BoardOptions boardOptions(int artifacts, int closePairs, double closeGap, std::uint64_t seed) {
    synth::BoardOptions bo;
    bo.artifacts = artifacts;
    bo.closePairs = closePairs;
    bo.closeGap = closeGap;
    bo.seed = seed;
    bo.targetEdge = 1.0;  // coarse ground truth meshes: the test is about grouping
    return bo;
}

bool insideConvex(const synth::Footprint& f, const Eigen::Vector2d& p) {
    for (std::size_t i = 0; i < f.size(); ++i) {
        const Eigen::Vector2d a = f[i], b = f[(i + 1) % f.size()];
        if ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x() < 0) return false;
    }
    return true;
}

// Adds a film of glass reflections across the board where no artifact lies (under an artifact
// the heads measure the artifact, the stronger return), stray points in the air and below
// the glass.
void addClutter(test::SampledBoard& b) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<float> u(0, 1);
    for (float x = 0; x < 1050; x += 0.7f)
        for (float y = 200; y < 260; y += 0.7f) {
            bool under = false;
            for (const auto& a : b.scene.artifacts) under = under || insideConvex(a.footprint, {x, y});
            if (under) continue;
            b.points.addPoint({x, y, 0.03f * (u(rng) - 0.5f)});
            b.artifact.push_back(-1);
        }
    for (int i = 0; i < 300; ++i) {
        b.points.addPoint({1050 * u(rng), 550 * u(rng), 20 + 60 * u(rng)});
        b.artifact.push_back(-1);
    }
    for (int i = 0; i < 100; ++i) {
        b.points.addPoint({1050 * u(rng), 550 * u(rng), -1 - u(rng)});
        b.artifact.push_back(-1);
    }
}

struct Match {
    std::vector<int> groupOfArtifact;  // -1: not found
    int wrongGroups = 0;
    double worstRecallBand = 1;        // of an artifact's points on the glass (its contact patch)
};

// Every artifact must be the majority of exactly one group that holds 99.9 % of its points
// above the glass band (a few beside its contact with the glass may link to it only through
// the glass band, and go as stray) and nothing else but a few glass points; of its points in the glass band
// (where it touches the glass) those at the footprint's edge may be rejected with the glass.
Match check(const test::SampledBoard& b, const proc::GroupingResult& r, float band) {
    const int na = static_cast<int>(b.scene.artifacts.size());
    Match m;
    m.groupOfArtifact.assign(static_cast<std::size_t>(na), -1);
    std::vector<std::size_t> above(static_cast<std::size_t>(na), 0), low(static_cast<std::size_t>(na), 0);
    for (std::size_t i = 0; i < b.artifact.size(); ++i)
        if (b.artifact[i] >= 0) ++(b.points.zs()[i] > band ? above : low)[static_cast<std::size_t>(b.artifact[i])];
    for (const auto& g : r.groups) {
        std::map<int, std::size_t> countAbove, countLow;
        for (auto i : g.points) ++(b.points.zs()[i] > band ? countAbove : countLow)[b.artifact[i]];
        int best = -1;
        std::size_t bestN = 0;
        for (auto [a, n] : countAbove)
            if (n > bestN) { best = a; bestN = n; }
        const double purity = static_cast<double>(bestN + countLow[best]) / static_cast<double>(g.points.size());
        const double recall = best >= 0 ? static_cast<double>(bestN) / static_cast<double>(above[static_cast<std::size_t>(best)]) : 0;
        if (best < 0 || purity < 0.999 || recall < 0.999 || m.groupOfArtifact[static_cast<std::size_t>(best)] >= 0) {
            ++m.wrongGroups;
            ADD_FAILURE() << "group " << g.id << ": artifact " << best << ", purity " << purity << ", recall above the glass " << recall;
            continue;
        }
        m.groupOfArtifact[static_cast<std::size_t>(best)] = g.id;
        if (low[static_cast<std::size_t>(best)])
            m.worstRecallBand = std::min(m.worstRecallBand, static_cast<double>(countLow[best]) / static_cast<double>(low[static_cast<std::size_t>(best)]));
    }
    return m;
}

}  // namespace

TEST(Grouping, FiftyArtifactsEveryOneOnceCloseOnesFlagged) {
    test::SampledBoard b = test::sampleBoard(boardOptions(50, 4, 2.0, 11), 0.5);
    addClutter(b);
    const proc::GroupingResult r = proc::groupArtifacts(b.points);
    std::printf("%zu points, %zu groups, %zu glass, %zu below glass, %zu stray in %zu clusters, %.2f s\n",
                r.inputPoints, r.groups.size(), r.glassPoints, r.belowGlassPoints, r.strayPoints, r.strayClusters, r.seconds);
    ASSERT_EQ(r.groups.size(), 50u);
    const Match m = check(b, r, static_cast<float>(proc::GroupingOptions{}.glassBand));
    std::printf("worst share of an artifact's glass-band points kept: %.3f\n", m.worstRecallBand);
    EXPECT_EQ(m.wrongGroups, 0);
    EXPECT_GT(m.worstRecallBand, 0.75);
    for (int g : m.groupOfArtifact) EXPECT_GE(g, 0);
    EXPECT_EQ(r.belowGlassPoints, 100u);
    EXPECT_GE(r.strayPoints, 290u);  // the points in the air; a few may land near an artifact
    EXPECT_GT(r.glassPoints, 100000u);

    // The close pairs are flagged, each naming the other; nobody else is.
    ASSERT_EQ(b.scene.closePairs.size(), 4u);
    std::vector<bool> inPair(r.groups.size(), false);
    for (const auto& p : b.scene.closePairs) {
        const auto& ga = r.groups[static_cast<std::size_t>(m.groupOfArtifact[static_cast<std::size_t>(p.a)])];
        const int gb = m.groupOfArtifact[static_cast<std::size_t>(p.b)];
        inPair[static_cast<std::size_t>(ga.id)] = inPair[static_cast<std::size_t>(gb)] = true;
        EXPECT_TRUE(ga.flags & proc::kGroupClose);
        ASSERT_FALSE(ga.close.empty());
        EXPECT_EQ(ga.close.front().group, gb);
        EXPECT_GE(ga.close.front().gap, 1.9);  // the footprints' gap is a lower bound in 3D
        EXPECT_FALSE(ga.describeFlags().empty());
    }
    int touching = 0;
    double minSolidity = 1;
    for (const auto& g : r.groups) {
        if (!inPair[static_cast<std::size_t>(g.id)]) {
            EXPECT_FALSE(g.flags & proc::kGroupClose) << g.describeFlags();
        }
        touching += (g.flags & proc::kGroupTouching) ? 1 : 0;
        minSolidity = std::min(minSolidity, g.solidity);
    }
    std::printf("least solid footprint of a single artifact: %.3f\n", minSolidity);
    EXPECT_EQ(touching, 0);
}

TEST(Grouping, TwoArtifactsTouchingAreOneGroupFlagged) {
    test::SampledBoard b = test::sampleBoard(boardOptions(6, 1, 0.3, 4), 0.5);
    const proc::GroupingResult r = proc::groupArtifacts(b.points);
    ASSERT_EQ(r.groups.size(), 5u);
    int flagged = 0;
    for (const auto& g : r.groups) {
        std::map<int, std::size_t> count;
        for (auto i : g.points) ++count[b.artifact[i]];
        const bool two = count.size() == 2;
        std::printf("group %d: %zu artifacts, solidity %.3f, parts %d\n", g.id, count.size(), g.solidity, g.footprintParts);
        EXPECT_EQ(two, (g.flags & proc::kGroupTouching) != 0) << g.describeFlags() << " parts " << g.footprintParts;
        flagged += two;
    }
    EXPECT_EQ(flagged, 1);
}

TEST(Grouping, OneArtifactCutInTwoIsFlaggedSplit) {
    test::SampledBoard b = test::sampleBoard(boardOptions(3, 0, 2.0, 8), 0.5);
    // Remove a 2 mm band across the first artifact's far end: a piece comes loose.
    const auto& fp = b.scene.artifacts[0].footprint;
    (void)fp;
    Aabb box;
    for (std::size_t i = 0; i < b.points.size(); ++i)
        if (b.artifact[i] == 0) box.extend(b.points.position(i));
    const float cut = box.max.x() - 0.15f * box.size().x();
    std::vector<std::uint32_t> keep;
    std::vector<std::int32_t> art;
    for (std::size_t i = 0; i < b.points.size(); ++i) {
        const float x = b.points.xs()[i];
        if (b.artifact[i] == 0 && x > cut - 1.0f && x < cut + 1.0f) continue;
        keep.push_back(static_cast<std::uint32_t>(i));
        art.push_back(b.artifact[i]);
    }
    const PointCloud cutCloud = b.points.select(keep);
    const proc::GroupingResult r = proc::groupArtifacts(cutCloud);
    ASSERT_EQ(r.groups.size(), 4u);
    int split = 0;
    for (const auto& g : r.groups) split += (g.flags & proc::kGroupSplit) ? 1 : 0;
    EXPECT_EQ(split, 2);
}

TEST(Grouping, SameGroupsOnAnyNumberOfThreads) {
    test::SampledBoard b = test::sampleBoard(boardOptions(8, 1, 2.0, 2), 0.6);
    proc::GroupingResult one;
    {
        tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
        one = proc::groupArtifacts(b.points);
    }
    const proc::GroupingResult many = proc::groupArtifacts(b.points);
    ASSERT_EQ(one.groups.size(), many.groups.size());
    for (std::size_t i = 0; i < one.groups.size(); ++i) {
        EXPECT_EQ(one.groups[i].points, many.groups[i].points);
        EXPECT_EQ(one.groups[i].flags, many.groups[i].flags);
    }
}

TEST(Grouping, RejectsABadLinkDistance) {
    proc::GroupingOptions o;
    o.linkDistance = 0;
    EXPECT_THROW(proc::groupArtifacts(PointCloud{}, o), InvalidArgument);
}
