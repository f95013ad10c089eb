// gridAllNeighbors against the k-d tree's table (KnnIndex::allNeighbors), on clouds whose
// rows the grid proves and on clouds where it must leave rows to the tree.
#include "geometry/grid_neighbors.h"

#include "base/error.h"
#include "geometry/knn_index.h"
#include "geometry/spatial_order.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace lithoscan;

namespace {

// A scan-like sample: a sphere of radius 20 mm at about 0.3 mm, with noise, in Morton order.
std::vector<Eigen::Vector3f> sphereScan(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> g(0.f, 1.f);
    PointCloud c;
    for (std::size_t i = 0; i < n; ++i) {
        Eigen::Vector3f d(g(rng), g(rng), g(rng));
        c.addPoint(d.normalized() * (20.f + 0.02f * g(rng)));
    }
    std::vector<Eigen::Vector3f> pts;
    for (const std::uint32_t i : mortonOrder(c)) pts.push_back(c.position(i));
    return pts;
}

NeighborTable sized(std::size_t n, std::size_t k) {
    NeighborTable t;
    t.k = k;
    t.index.assign(n * k, UINT32_MAX);
    t.squaredDistance.assign(n * k, -1.f);
    return t;
}

// The rows the grid proved are the tree's: the same distances, and neighbours at them (ties,
// which duplicates make common, may be ordered otherwise: the grid orders them by index).
void expectProvenRowsAreTheTrees(const std::vector<Eigen::Vector3f>& pts, const NeighborTable& grid,
                                 const std::vector<std::uint32_t>& left) {
    const NeighborTable tree = KnnIndex(std::span<const Eigen::Vector3f>(pts)).allNeighbors(grid.k);
    std::vector<std::uint8_t> unproven(pts.size(), 0);
    for (const std::uint32_t i : left) unproven[i] = 1;
    std::size_t rows = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        if (unproven[i]) continue;
        ++rows;
        // Each neighbour lies at the distance listed, once, and is not the point itself: with
        // the distances equal to the tree's, the row is a k-nearest row (ties may pick others).
        std::vector<std::uint32_t> seen;
        for (std::size_t j = 0; j < grid.k; ++j) {
            ASSERT_EQ(grid.squaredDistance[i * grid.k + j], tree.squaredDistance[i * grid.k + j]) << "row " << i;
            const std::uint32_t nb = grid.index[i * grid.k + j];
            ASSERT_LT(nb, pts.size());
            ASSERT_NE(nb, i);
            const Eigen::Vector3f d = pts[i] - pts[nb];
            ASSERT_EQ(d.x() * d.x() + d.y() * d.y() + d.z() * d.z(), grid.squaredDistance[i * grid.k + j]);
            seen.push_back(nb);
        }
        std::sort(seen.begin(), seen.end());
        ASSERT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end()) << "row " << i;
    }
    EXPECT_GT(rows, 0u);
}

}  // namespace

TEST(GridNeighbors, AScanIsProvenRowByRowAndMatchesTheTree) {
    const auto pts = sphereScan(40000, 1);
    NeighborTable grid = sized(pts.size(), 12);
    const auto left = gridAllNeighbors(pts, grid);
    EXPECT_LT(left.size(), pts.size() / 50);  // a scan is the grid's case
    expectProvenRowsAreTheTrees(pts, grid, left);
    EXPECT_TRUE(std::is_sorted(left.begin(), left.end()));
}

TEST(GridNeighbors, PointsInNoOrderGiveTheSameTable) {
    auto pts = sphereScan(20000, 2);
    NeighborTable sortedTable = sized(pts.size(), 10);
    gridAllNeighbors(pts, sortedTable);
    // Reverse the cloud: the cell size starts from runs of neighbouring indices and must be
    // corrected, and the rows come out the same (renumbered).
    std::vector<Eigen::Vector3f> shuffled(pts.rbegin(), pts.rend());
    std::mt19937 rng(3);
    std::vector<std::uint32_t> perm(pts.size());
    std::iota(perm.begin(), perm.end(), 0u);
    std::shuffle(perm.begin(), perm.end(), rng);
    for (std::size_t i = 0; i < pts.size(); ++i) shuffled[i] = pts[perm[i]];
    NeighborTable table = sized(pts.size(), 10);
    const auto left = gridAllNeighbors(shuffled, table);
    EXPECT_LT(left.size(), pts.size() / 50);
    expectProvenRowsAreTheTrees(shuffled, table, left);
}

TEST(GridNeighbors, StraysAndSparsePartsAreLeftToTheTree) {
    auto pts = sphereScan(20000, 4);
    // A few strays far off the surface and a sparse line: their neighbours are not in the 27
    // cells around them, so their rows cannot be proven there.
    for (int i = 0; i < 5; ++i) pts.push_back({40.f + 7.f * float(i), 0.f, 0.f});
    for (int i = 0; i < 30; ++i) pts.push_back({-30.f - 1.5f * float(i), 5.f, 5.f});
    NeighborTable grid = sized(pts.size(), 12);
    const auto left = gridAllNeighbors(pts, grid);
    for (std::uint32_t i = 20000; i < pts.size(); ++i)
        EXPECT_TRUE(std::binary_search(left.begin(), left.end(), i)) << "point " << i << " was proven";
    expectProvenRowsAreTheTrees(pts, grid, left);
    // indexWithNeighbors gives the whole table, the tree's rows for the rest.
    const auto [index, table] = indexWithNeighbors(pts, 12);
    const NeighborTable tree = index.allNeighbors(12);
    EXPECT_TRUE(std::equal(table.squaredDistance.begin(), table.squaredDistance.end(), tree.squaredDistance.begin(),
                           tree.squaredDistance.end()));
}

TEST(GridNeighbors, DuplicatesAreNeighboursButThePointItselfIsNot) {
    auto pts = sphereScan(5000, 5);
    const std::size_t n = pts.size();
    for (std::size_t i = 0; i < n; i += 10) pts.push_back(pts[i]);  // one in ten scanned twice
    NeighborTable grid = sized(pts.size(), 8);
    const auto left = gridAllNeighbors(pts, grid);
    expectProvenRowsAreTheTrees(pts, grid, left);
    std::vector<std::uint8_t> unproven(pts.size(), 0);
    for (const std::uint32_t i : left) unproven[i] = 1;
    for (std::size_t i = 0; i < n; i += 10) {
        if (unproven[i]) continue;
        EXPECT_EQ(grid.squaredDistance[i * 8], 0.f);
        EXPECT_EQ(grid.index[i * 8], n + i / 10);  // its twin, at distance 0
    }
}

TEST(GridNeighbors, SmallFlatOrDegenerateCloudsAreLeftToTheTree) {
    // Below a few hundred points the tree alone is as fast: every row is left.
    auto small = sphereScan(300, 6);
    NeighborTable t = sized(small.size(), 6);
    EXPECT_EQ(gridAllNeighbors(small, t).size(), small.size());
    // All points in one place: no cell size.
    std::vector<Eigen::Vector3f> same(2000, Eigen::Vector3f(1.f, 2.f, 3.f));
    NeighborTable s = sized(same.size(), 6);
    EXPECT_EQ(gridAllNeighbors(same, s).size(), same.size());
    // A flat grid and a line are still proven (flat boxes have one layer of cells).
    std::vector<Eigen::Vector3f> flat;
    for (int x = 0; x < 100; ++x)
        for (int y = 0; y < 60; ++y) flat.push_back({0.3f * float(x), 0.3f * float(y) + 0.01f * float(x % 3), 0.f});
    NeighborTable f = sized(flat.size(), 12);
    const auto leftFlat = gridAllNeighbors(flat, f);
    EXPECT_LT(leftFlat.size(), flat.size() / 2);
    expectProvenRowsAreTheTrees(flat, f, leftFlat);
    std::vector<Eigen::Vector3f> line;
    for (int i = 0; i < 3000; ++i) line.push_back({0.1f * float(i) + 0.001f * float(i % 7), 0.f, 0.f});
    NeighborTable l = sized(line.size(), 4);
    const auto leftLine = gridAllNeighbors(line, l);
    expectProvenRowsAreTheTrees(line, l, leftLine);
    // A table sized for another cloud is refused.
    NeighborTable wrong = sized(10, 6);
    EXPECT_THROW(gridAllNeighbors(flat, wrong), InvalidArgument);
}
