// KnnIndex: nearest-neighbour queries over a point cloud, with nanoflann's k-d tree behind a
// small interface (public headers of core never expose nanoflann, DESIGN.md section 2).
// Step (1) of Gopi's method (seed paper section II) and the basis of normals, merging and
// grouping. Distances in and out are in millimetres (not squared) unless a name says squared.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "base/progress.h"
#include "base/uninitialized_allocator.h"
#include "geometry/point_cloud.h"

namespace lithoscan {

// k neighbours of every point of a cloud, flattened: neighbours of point i are
// index[i*k .. i*k+k), nearest first; squaredDistance likewise.
struct NeighborTable {
    std::size_t k = 0;
    std::vector<std::uint32_t, UninitializedAllocator<std::uint32_t>> index;
    std::vector<float, UninitializedAllocator<float>> squaredDistance;

    std::size_t pointCount() const noexcept { return k ? index.size() / k : 0; }
    std::span<const std::uint32_t> neighbors(std::size_t i) const noexcept { return {index.data() + i * k, k}; }
    std::span<const float> squaredDistances(std::size_t i) const noexcept {
        return {squaredDistance.data() + i * k, k};
    }
};

struct Neighbor {
    std::uint32_t index;
    float squaredDistance;
};

class KnnIndex {
public:
    // Copies the positions (12 bytes a point) so the index does not depend on the cloud's life.
    explicit KnnIndex(const PointCloud& cloud);
    explicit KnnIndex(std::span<const Eigen::Vector3f> points);
    ~KnnIndex();
    KnnIndex(KnnIndex&&) noexcept;
    KnnIndex& operator=(KnnIndex&&) noexcept;
    KnnIndex(const KnnIndex&) = delete;
    KnnIndex& operator=(const KnnIndex&) = delete;

    std::size_t size() const noexcept;
    const Eigen::Vector3f& point(std::size_t i) const noexcept;

    // Up to k nearest points to q, nearest first. Returns how many were found (< k only when
    // the cloud is smaller than k).
    std::size_t knn(const Eigen::Vector3f& q, std::size_t k, std::vector<Neighbor>& out) const;
    // All points within `radius` of q, nearest first.
    std::size_t radius(const Eigen::Vector3f& q, float radius, std::vector<Neighbor>& out) const;
    // Index of and distance to the nearest point; the index is UINT32_MAX for an empty index.
    Neighbor nearest(const Eigen::Vector3f& q) const;
    float nearestDistance(const Eigen::Vector3f& q) const;
    // Whether some point lies within r of q (distance <= r): the search stops at the first one found, so
    // this is cheaper than nearest() where the answer is mostly yes (the merging rule).
    bool anyWithin(const Eigen::Vector3f& q, float r) const;

    // k neighbours of every indexed point, in parallel; the point itself is left out, so each
    // row holds its k nearest other points. k is clamped to size() - 1.
    NeighborTable allNeighbors(std::size_t k, const Progress& progress = {}) const;
    // The same into a table whose k is set and whose arrays are sized for every point already.
    void allNeighborsInto(NeighborTable& table, const Progress& progress = {}) const;
    // The same for the listed rows only (indices of indexed points); the table's other rows
    // are left as they are.
    void neighborRowsInto(NeighborTable& table, std::span<const std::uint32_t> rows, const Progress& progress = {}) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// KnnIndex(points) and its allNeighbors(k), the same table. nanoflann builds the tree on one
// thread while a uniform grid finds the rows on the other (gridAllNeighbors: four times as
// fast for a scan); the tree then searches the few rows that the grid could not prove.
// Fastest for points in a spatial order (mortonOrder).
std::pair<KnnIndex, NeighborTable> indexWithNeighbors(std::span<const Eigen::Vector3f> points, std::size_t k,
                                                      const Progress& progress = {});

// The k nearest neighbours of every point of `subset` among the subset's own points, with
// rows in the subset's order and neighbours as positions in `subset` (a table as from a
// KnnIndex built on the subset alone, without building one). `all` is index.allNeighbors(..)
// over every indexed point: a row whose nearest points include k members of the subset gives
// them as they are, the few others (points beside the subset's border) are searched again in
// `index` with more neighbours until k members are found. k is clamped to subset.size() - 1.
// `all` may come without its distances (squaredDistance emptied to save memory): they are then
// measured again, to the same values.
NeighborTable subsetNeighbors(const KnnIndex& index, const NeighborTable& all, std::span<const std::uint32_t> subset,
                              std::size_t k, const Progress& progress = {});

// |q - p|^2 summed as nanoflann's L2 metric sums it (x, y, z in turn from the query): a
// distance measured again, or found otherwise than by the tree, is then the tree's float.
inline float squaredDistanceAsSearched(const Eigen::Vector3f& q, const Eigen::Vector3f& p) noexcept {
    float r = 0.f;
    for (int i = 0; i < 3; ++i) {
        const float d = q[i] - p[i];
        r += d * d;
    }
    return r;
}

// Mean distance from each point to its nearest other point: the cloud's sample spacing, the
// unit of the paper's merging rule and slice thickness.
double meanSpacing(const NeighborTable& table);

}  // namespace lithoscan
