#include "geometry/knn_index.h"

#include "base/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace lithoscan;

namespace {

PointCloud randomCloud(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-10.f, 10.f);
    PointCloud c;
    for (std::size_t i = 0; i < n; ++i) c.addPoint({u(rng), u(rng), u(rng)});
    return c;
}

std::vector<float> bruteForceSquared(const PointCloud& c, const Eigen::Vector3f& q) {
    std::vector<float> d;
    for (std::size_t i = 0; i < c.size(); ++i) d.push_back((c.position(i) - q).squaredNorm());
    std::sort(d.begin(), d.end());
    return d;
}

}  // namespace

TEST(KnnIndex, KnnMatchesBruteForce) {
    const PointCloud c = randomCloud(2000, 1);
    const KnnIndex index(c);
    std::vector<Neighbor> out;
    const Eigen::Vector3f q(0.5f, -1.f, 2.f);
    ASSERT_EQ(index.knn(q, 12, out), 12u);
    const auto truth = bruteForceSquared(c, q);
    for (std::size_t j = 0; j < 12; ++j) {
        EXPECT_FLOAT_EQ(out[j].squaredDistance, truth[j]);
        EXPECT_FLOAT_EQ((c.position(out[j].index) - q).squaredNorm(), truth[j]);
    }
}

TEST(KnnIndex, RadiusFindsExactlyThePointsInside) {
    const PointCloud c = randomCloud(3000, 2);
    const KnnIndex index(c);
    std::vector<Neighbor> out;
    const Eigen::Vector3f q(1, 1, 1);
    index.radius(q, 3.f, out);
    const auto truth = bruteForceSquared(c, q);
    const auto inside = std::count_if(truth.begin(), truth.end(), [](float d2) { return d2 <= 9.f; });
    EXPECT_EQ(static_cast<long>(out.size()), inside);
    EXPECT_TRUE(std::is_sorted(out.begin(), out.end(),
                               [](const Neighbor& a, const Neighbor& b) { return a.squaredDistance < b.squaredDistance; }));
}

TEST(KnnIndex, NearestDistanceAndEmptyIndex) {
    PointCloud c;
    c.addPoint({0, 0, 0});
    c.addPoint({3, 4, 0});
    const KnnIndex index(c);
    EXPECT_FLOAT_EQ(index.nearestDistance({3, 4, 1}), 1.f);
    EXPECT_EQ(index.nearest({3, 4, 1}).index, 1u);
    const KnnIndex empty{PointCloud{}};
    EXPECT_EQ(empty.nearest({0, 0, 0}).index, UINT32_MAX);
    std::vector<Neighbor> out;
    EXPECT_EQ(empty.knn({0, 0, 0}, 5, out), 0u);
}

TEST(KnnIndex, AllNeighborsLeaveThePointItselfOut) {
    const PointCloud c = randomCloud(500, 3);
    const KnnIndex index(c);
    const NeighborTable t = index.allNeighbors(8);
    ASSERT_EQ(t.pointCount(), 500u);
    for (std::size_t i = 0; i < 500; ++i) {
        const auto nb = t.neighbors(i);
        EXPECT_EQ(std::count(nb.begin(), nb.end(), static_cast<std::uint32_t>(i)), 0);
        const auto truth = bruteForceSquared(c, c.position(i));  // truth[0] is the point itself
        EXPECT_FLOAT_EQ(t.squaredDistances(i)[0], truth[1]);
        EXPECT_FLOAT_EQ(t.squaredDistances(i)[7], truth[8]);
    }
}

TEST(KnnIndex, DuplicatePointsAreEachOthersNeighbours) {
    PointCloud c;
    for (int i = 0; i < 4; ++i) c.addPoint({1, 1, 1});
    c.addPoint({5, 5, 5});
    const KnnIndex index(c);
    const NeighborTable t = index.allNeighbors(3);
    for (std::size_t i = 0; i < 4; ++i) {
        for (float d2 : t.squaredDistances(i)) EXPECT_EQ(d2, 0.f);
        const auto nb = t.neighbors(i);
        EXPECT_EQ(std::count(nb.begin(), nb.end(), static_cast<std::uint32_t>(i)), 0);
    }
}

TEST(KnnIndex, KIsClampedToTheCloud) {
    const PointCloud c = randomCloud(4, 4);
    const NeighborTable t = KnnIndex(c).allNeighbors(10);
    EXPECT_EQ(t.k, 3u);
    EXPECT_EQ(t.pointCount(), 4u);
}

TEST(KnnIndex, MeanSpacingOfAGridIsItsPitch) {
    PointCloud c;
    for (int i = 0; i < 40; ++i)
        for (int j = 0; j < 40; ++j) c.addPoint({0.25f * i, 0.25f * j, 0.f});
    const NeighborTable t = KnnIndex(c).allNeighbors(4);
    EXPECT_NEAR(meanSpacing(t), 0.25, 1e-6);
}

namespace {

// A subset's table from the whole cloud's must equal the table of an index built on the
// subset alone (distances compared: equal distances may come in either order).
void expectSameAsOwnIndex(const PointCloud& c, const std::vector<std::uint32_t>& subset, std::size_t k) {
    const KnnIndex index(c);
    const NeighborTable all = index.allNeighbors(k);
    const NeighborTable got = subsetNeighbors(index, all, subset, k);
    std::vector<Eigen::Vector3f> pts;
    for (std::uint32_t g : subset) pts.push_back(c.position(g));
    const NeighborTable want = KnnIndex(std::span<const Eigen::Vector3f>(pts)).allNeighbors(k);
    ASSERT_EQ(got.k, want.k);
    ASSERT_EQ(got.pointCount(), subset.size());
    for (std::size_t i = 0; i < subset.size(); ++i)
        for (std::size_t j = 0; j < got.k; ++j) {
            ASSERT_FLOAT_EQ(got.squaredDistances(i)[j], want.squaredDistances(i)[j]) << "row " << i;
            const std::uint32_t n = got.neighbors(i)[j];
            ASSERT_LT(n, subset.size());
            EXPECT_FLOAT_EQ((pts[n] - pts[i]).squaredNorm(), got.squaredDistances(i)[j]);
        }
}

}  // namespace

TEST(KnnIndex, SubsetNeighboursOfHalfASpaceAreTheSubsetsOwn) {
    const PointCloud c = randomCloud(4000, 3);
    std::vector<std::uint32_t> below;  // a layer: the points on one side of a plane
    for (std::uint32_t i = 0; i < c.size(); ++i)
        if (c.position(i).z() + 0.3f * c.position(i).x() < 1.f) below.push_back(i);
    expectSameAsOwnIndex(c, below, 12);
}

TEST(KnnIndex, SubsetNeighboursOfScatteredMembersAreTheSubsetsOwn) {
    // Every 40th point: its members are far beyond the whole cloud's nearest points, the case
    // that a wider search of the whole index cannot serve.
    const PointCloud c = randomCloud(4000, 4);
    std::vector<std::uint32_t> sparse;
    for (std::uint32_t i = 0; i < c.size(); i += 40) sparse.push_back(i);
    expectSameAsOwnIndex(c, sparse, 8);
}

TEST(KnnIndex, SubsetNeighboursOfMembersStrandedAmongOthers) {
    // A layer's points on the other side of a blade: three members on a plane 40 spacings away
    // from the rest of their subset, among points of the other subset. Their members are beyond
    // any widened search of the whole cloud's rows and are measured against every member.
    PointCloud c;
    std::vector<std::uint32_t> subset;
    for (int j = 0; j < 40; ++j)
        for (int i = 0; i < 40; ++i) {
            subset.push_back(static_cast<std::uint32_t>(c.size()));
            c.addPoint({float(i), float(j), 0.f});
            if (i == 20 && j >= 19 && j <= 21) subset.push_back(static_cast<std::uint32_t>(c.size()));
            c.addPoint({float(i) + 0.5f, float(j) + 0.5f, 40.f});
        }
    std::sort(subset.begin(), subset.end());
    expectSameAsOwnIndex(c, subset, 8);
}

TEST(KnnIndex, SubsetNeighboursOfATableWithoutDistancesAreTheSame) {
    // The reconstruction drops the whole cloud's distances once it has taken layers: they are
    // measured again, to the very same floats.
    const PointCloud c = randomCloud(4000, 9);
    const KnnIndex index(c);
    const NeighborTable all = index.allNeighbors(12);
    NeighborTable bare = all;
    bare.squaredDistance.clear();
    std::vector<std::uint32_t> below;
    for (std::uint32_t i = 0; i < c.size(); ++i)
        if (c.position(i).z() + 0.3f * c.position(i).x() < 1.f) below.push_back(i);
    const NeighborTable want = subsetNeighbors(index, all, below, 12);
    const NeighborTable got = subsetNeighbors(index, bare, below, 12);
    EXPECT_TRUE(std::equal(got.index.begin(), got.index.end(), want.index.begin(), want.index.end()));
    EXPECT_TRUE(std::equal(got.squaredDistance.begin(), got.squaredDistance.end(), want.squaredDistance.begin(),
                           want.squaredDistance.end()));
    NeighborTable torn = all;
    torn.squaredDistance.resize(7);
    EXPECT_THROW(subsetNeighbors(index, torn, below, 12), InvalidArgument);
}

TEST(KnnIndex, IndexWithNeighboursIsTheIndexAndItsTable) {
    const PointCloud c = randomCloud(3000, 8);
    std::vector<Eigen::Vector3f> pts;
    for (std::size_t i = 0; i < c.size(); ++i) pts.push_back(c.position(i));
    const auto [index, table] = indexWithNeighbors(pts, 10);
    const NeighborTable want = KnnIndex(c).allNeighbors(10);
    EXPECT_EQ(index.size(), c.size());
    EXPECT_EQ(table.k, want.k);
    EXPECT_TRUE(std::equal(table.index.begin(), table.index.end(), want.index.begin(), want.index.end()));
    EXPECT_TRUE(std::equal(table.squaredDistance.begin(), table.squaredDistance.end(), want.squaredDistance.begin(),
                           want.squaredDistance.end()));
    NeighborTable wrong;
    wrong.k = 10;
    wrong.index.resize(5);
    wrong.squaredDistance.resize(5);
    EXPECT_THROW(index.allNeighborsInto(wrong), InvalidArgument);
}

TEST(KnnIndex, SubsetNeighboursClampKAndRejectAForeignTable) {
    const PointCloud c = randomCloud(100, 5);
    const KnnIndex index(c);
    const NeighborTable all = index.allNeighbors(6);
    const std::vector<std::uint32_t> three{4, 50, 90};
    EXPECT_EQ(subsetNeighbors(index, all, three, 6).k, 2u);
    const NeighborTable other = KnnIndex(randomCloud(50, 6)).allNeighbors(6);
    EXPECT_THROW(subsetNeighbors(index, other, three, 6), InvalidArgument);
}
