#include "geometry/knn_index.h"

#include "base/error.h"
#include "geometry/grid_neighbors.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>

#include <nanoflann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

namespace lithoscan {
namespace {

// nanoflann's dataset adaptor over a contiguous array of points.
struct PointArray {
    std::vector<Eigen::Vector3f> pts;
    std::size_t kdtree_get_point_count() const { return pts.size(); }
    float kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][static_cast<Eigen::Index>(dim)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointArray>, PointArray, 3,
                                                 std::uint32_t>;

// Leaf size: for the k of 10-30 that the stages use, 20 builds 15 % faster than 10 and
// answers 5 % faster (1M scan points, k = 12); 6 and 32 were slower.
constexpr std::size_t kLeafSize = 20;


// One row of an all-neighbours table from the tree: the k + 1 nearest, the point itself left
// out. It is usually first, but duplicates may come before it: it is dropped wherever it
// stands, otherwise the farthest is.
struct RowSearch {
    std::size_t k;
    std::vector<std::uint32_t> idx;
    std::vector<float> d2;
    explicit RowSearch(std::size_t k_) : k(k_), idx(k_ + 1), d2(k_ + 1) {}
    void fill(const Tree& tree, const std::vector<Eigen::Vector3f>& pts, std::size_t i, NeighborTable& table) {
        const std::size_t found = tree.knnSearch(pts[i].data(), k + 1, idx.data(), d2.data());
        std::size_t out = i * k, taken = 0;
        bool skipped = false;
        for (std::size_t j = 0; j < found && taken < k; ++j) {
            if (!skipped && idx[j] == i) {
                skipped = true;
                continue;
            }
            table.index[out + taken] = idx[j];
            table.squaredDistance[out + taken] = d2[j];
            ++taken;
        }
    }
};

}  // namespace

struct KnnIndex::Impl {
    PointArray data;
    Tree tree;
    explicit Impl(std::vector<Eigen::Vector3f> pts)
        : data{std::move(pts)}, tree(3, data, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {
        tree.buildIndex();
    }
};

namespace {
std::vector<Eigen::Vector3f> positionsOf(const PointCloud& c) {
    std::vector<Eigen::Vector3f> pts(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) pts[i] = c.position(i);
    return pts;
}
}  // namespace

KnnIndex::KnnIndex(const PointCloud& cloud) : impl_(std::make_unique<Impl>(positionsOf(cloud))) {}
KnnIndex::KnnIndex(std::span<const Eigen::Vector3f> points)
    : impl_(std::make_unique<Impl>(std::vector<Eigen::Vector3f>(points.begin(), points.end()))) {}
KnnIndex::~KnnIndex() = default;
KnnIndex::KnnIndex(KnnIndex&&) noexcept = default;
KnnIndex& KnnIndex::operator=(KnnIndex&&) noexcept = default;

std::size_t KnnIndex::size() const noexcept { return impl_->data.pts.size(); }
const Eigen::Vector3f& KnnIndex::point(std::size_t i) const noexcept { return impl_->data.pts[i]; }

std::size_t KnnIndex::knn(const Eigen::Vector3f& q, std::size_t k, std::vector<Neighbor>& out) const {
    k = std::min(k, size());
    out.resize(k);
    if (k == 0) return 0;
    std::uint32_t idx[64];
    float d2[64];
    std::vector<std::uint32_t> bigIdx;
    std::vector<float> bigD2;
    std::uint32_t* ip = idx;
    float* dp = d2;
    if (k > 64) {
        bigIdx.resize(k);
        bigD2.resize(k);
        ip = bigIdx.data();
        dp = bigD2.data();
    }
    const std::size_t found = impl_->tree.knnSearch(q.data(), k, ip, dp);
    out.resize(found);
    for (std::size_t j = 0; j < found; ++j) out[j] = {ip[j], dp[j]};
    return found;
}

std::size_t KnnIndex::radius(const Eigen::Vector3f& q, float r, std::vector<Neighbor>& out) const {
    std::vector<std::pair<std::uint32_t, float>> hits;
    nanoflann::SearchParams params;
    params.sorted = true;
    impl_->tree.radiusSearch(q.data(), r * r, hits, params);
    out.resize(hits.size());
    for (std::size_t j = 0; j < hits.size(); ++j) out[j] = {hits[j].first, hits[j].second};
    return out.size();
}

Neighbor KnnIndex::nearest(const Eigen::Vector3f& q) const {
    if (size() == 0) return {UINT32_MAX, std::numeric_limits<float>::infinity()};
    std::uint32_t i = 0;
    float d2 = 0;
    impl_->tree.knnSearch(q.data(), 1, &i, &d2);
    return {i, d2};
}

float KnnIndex::nearestDistance(const Eigen::Vector3f& q) const { return std::sqrt(nearest(q).squaredDistance); }

namespace {
// A nanoflann result set that only asks "is anything within r (inclusive)": the search is pruned at r and
// ends at the first point inside.
struct AnyWithin {
    using DistanceType = float;
    using IndexType = std::uint32_t;
    float r2;
    bool found = false;
    bool full() const { return true; }
    bool addPoint(float d2, std::uint32_t) {
        if (d2 <= r2) found = true;
        return !found;
    }
    float worstDist() const { return r2; }
};
}  // namespace

bool KnnIndex::anyWithin(const Eigen::Vector3f& q, float r) const {
    if (size() == 0) return false;
    AnyWithin result{r * r};
    impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
    return result.found;
}

NeighborTable KnnIndex::allNeighbors(std::size_t k, const Progress& progress) const {
    NeighborTable table;
    const std::size_t n = size();
    if (n < 2) return table;
    table.k = std::min(k, n - 1);
    table.index.resize(n * table.k);
    table.squaredDistance.resize(n * table.k);
    allNeighborsInto(table, progress);
    return table;
}

void KnnIndex::allNeighborsInto(NeighborTable& table, const Progress& progress) const {
    const std::size_t n = size(), k = table.k;
    if (n < 2 || k == 0) return;
    if (k > n - 1 || table.index.size() != n * k || table.squaredDistance.size() != n * k)
        throw InvalidArgument("allNeighborsInto: the table is not sized for this index");
    const std::size_t chunk = 16384;
    for (std::size_t begin = 0; begin < n; begin += chunk * 8) {
        progress.throwIfCancelled();
        const std::size_t end = std::min(n, begin + chunk * 8);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, 1024), [&](const auto& range) {
            RowSearch search(k);
            for (std::size_t i = range.begin(); i != range.end(); ++i) search.fill(impl_->tree, impl_->data.pts, i, table);
        });
        progress.report(static_cast<double>(end) / static_cast<double>(n), "neighbours");
    }
}

void KnnIndex::neighborRowsInto(NeighborTable& table, std::span<const std::uint32_t> rows,
                                const Progress& progress) const {
    const std::size_t n = size(), k = table.k;
    if (n < 2 || k == 0 || rows.empty()) return;
    if (k > n - 1 || table.index.size() != n * k || table.squaredDistance.size() != n * k)
        throw InvalidArgument("neighborRowsInto: the table is not sized for this index");
    progress.throwIfCancelled();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows.size(), 256), [&](const auto& range) {
        RowSearch search(k);
        for (std::size_t r = range.begin(); r != range.end(); ++r) {
            if (rows[r] >= n) throw InvalidArgument("neighborRowsInto: a row is not a point of this index");
            search.fill(impl_->tree, impl_->data.pts, rows[r], table);
        }
    });
}

std::pair<KnnIndex, NeighborTable> indexWithNeighbors(std::span<const Eigen::Vector3f> points, std::size_t k,
                                                      const Progress& progress) {
    std::optional<KnnIndex> index;
    NeighborTable table;
    const std::size_t n = points.size();
    std::vector<std::uint32_t> left;
    if (n >= 2) {
        table.k = std::min(k, n - 1);
        table.index.resize(n * table.k);
        table.squaredDistance.resize(n * table.k);
    }
    // The grid proves nearly every row (gridAllNeighbors) while one thread builds the tree for
    // the rest and for the callers' later queries.
    tbb::parallel_invoke([&] { index.emplace(points); },
                         [&] {
                             if (n >= 2) left = gridAllNeighbors(points, table, progress);
                         });
    if (!left.empty()) index->neighborRowsInto(table, left, progress);
    return {std::move(*index), std::move(table)};
}

namespace {
// The `count` nearest of `pts` to q by measuring every one, nearest first (ties by index, as a
// k-d tree would give them in no particular order: any is right).
void nearestByScan(std::span<const Eigen::Vector3f> pts, const Eigen::Vector3f& q, std::size_t count,
                   std::vector<Neighbor>& out) {
    auto nearer = [](const Neighbor& a, const Neighbor& b) {
        return a.squaredDistance != b.squaredDistance ? a.squaredDistance < b.squaredDistance : a.index < b.index;
    };
    out.clear();
    for (std::uint32_t j = 0; j < pts.size(); ++j) {
        const Neighbor c{j, (pts[j] - q).squaredNorm()};
        if (out.size() < count) {
            out.push_back(c);
            std::push_heap(out.begin(), out.end(), nearer);
        } else if (nearer(c, out.front())) {
            std::pop_heap(out.begin(), out.end(), nearer);
            out.back() = c;
            std::push_heap(out.begin(), out.end(), nearer);
        }
    }
    std::sort_heap(out.begin(), out.end(), nearer);
}
}  // namespace

NeighborTable subsetNeighbors(const KnnIndex& index, const NeighborTable& all, std::span<const std::uint32_t> subset,
                              std::size_t k, const Progress& progress) {
    NeighborTable table;
    const std::size_t m = subset.size();
    if (m < 2) return table;
    if (all.pointCount() != index.size()) throw InvalidArgument("subsetNeighbors: the table is not the index's");
    const bool measured = !all.squaredDistance.empty();
    if (measured && all.squaredDistance.size() != all.index.size())
        throw InvalidArgument("subsetNeighbors: the table's distances do not match its neighbours");
    // Row g's j-th distance, from the table or measured again as the search measured it.
    auto distance2 = [&](std::uint32_t g, std::size_t j) {
        if (measured) return all.squaredDistance[g * all.k + j];
        return squaredDistanceAsSearched(index.point(g), index.point(all.index[g * all.k + j]));
    };
    k = std::min(k, m - 1);
    table.k = k;
    table.index.resize(m * k);
    table.squaredDistance.resize(m * k);
    std::vector<std::uint32_t> local(index.size(), UINT32_MAX);
    for (std::size_t i = 0; i < m; ++i) local[subset[i]] = static_cast<std::uint32_t>(i);
    std::vector<std::uint32_t> far;  // rows left to the subset's own search
    std::mutex farMutex;
    const std::size_t chunk = 16384;
    for (std::size_t begin = 0; begin < m; begin += chunk * 8) {
        progress.throwIfCancelled();
        const std::size_t end = std::min(m, begin + chunk * 8);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, 1024), [&](const auto& range) {
            std::vector<Neighbor> found;
            for (std::size_t i = range.begin(); i != range.end(); ++i) {
                const std::uint32_t g = subset[i];
                std::uint32_t* outIdx = table.index.data() + i * k;
                float* outD2 = table.squaredDistance.data() + i * k;
                std::size_t taken = 0;
                const auto nb = all.neighbors(g);
                for (std::size_t j = 0; j < nb.size() && taken < k; ++j) {
                    if (local[nb[j]] == UINT32_MAX) continue;
                    outIdx[taken] = local[nb[j]];
                    outD2[taken] = distance2(g, j);
                    ++taken;
                }
                // Members are missing from the row (a point beside the subset's border): every
                // point in a ball twice, then four and eight times as wide as the row's reach
                // (sorted, so the first k members are the nearest); the few points whose members
                // are farther still are searched below.
                if (taken < k) {
                    float reach = std::sqrt(nb.empty() ? 0.f : distance2(g, nb.size() - 1));
                    if (!(reach > 0.f)) reach = std::sqrt(index.nearest(index.point(g)).squaredDistance);
                    for (int widen = 1; widen <= 3 && taken < k && reach > 0.f; ++widen) {
                        index.radius(index.point(g), reach * static_cast<float>(1 << widen), found);
                        taken = 0;
                        for (const Neighbor& f : found) {
                            if (f.index == g || local[f.index] == UINT32_MAX) continue;
                            outIdx[taken] = local[f.index];
                            outD2[taken] = f.squaredDistance;
                            if (++taken == k) break;
                        }
                    }
                    if (taken < k) {
                        const std::lock_guard lock(farMutex);
                        far.push_back(static_cast<std::uint32_t>(i));
                    }
                }
            }
        });
        progress.report(static_cast<double>(end) / static_cast<double>(m), "neighbours");
    }
    if (!far.empty()) {
        // Points whose members are nowhere near (a layer's point among the other layer's).
        std::sort(far.begin(), far.end());
        std::vector<Eigen::Vector3f> pts(m);
        for (std::size_t i = 0; i < m; ++i) pts[i] = index.point(subset[i]);
        auto store = [&](std::uint32_t i, std::span<const Neighbor> nearest) {
            std::size_t taken = 0;
            for (const Neighbor& f : nearest) {
                if (f.index == i || taken == k) continue;
                table.index[i * k + taken] = f.index;
                table.squaredDistance[i * k + taken] = f.squaredDistance;
                ++taken;
            }
        };
        // A few (the usual case, tens among a million) are cheaper to measure against every
        // member than a k-d tree of the subset is to build; many get the tree.
        constexpr std::size_t kBruteForceWork = std::size_t{1} << 26;
        if (far.size() * m <= kBruteForceWork) {
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, far.size(), 1), [&](const auto& range) {
                std::vector<Neighbor> heap;
                for (std::size_t r = range.begin(); r != range.end(); ++r) {
                    const std::uint32_t i = far[r];
                    nearestByScan(pts, pts[i], k + 1, heap);
                    store(i, heap);
                }
            });
        } else {
            const KnnIndex own{std::span<const Eigen::Vector3f>(pts)};
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, far.size(), 16), [&](const auto& range) {
                std::vector<Neighbor> found;
                for (std::size_t r = range.begin(); r != range.end(); ++r) {
                    const std::uint32_t i = far[r];
                    own.knn(pts[i], k + 1, found);
                    store(i, found);
                }
            });
        }
    }
    return table;
}

double meanSpacing(const NeighborTable& table) {
    const std::size_t n = table.pointCount();
    if (n == 0) return 0.0;
    // Deterministic reduction: the same sum whatever the thread count (DESIGN.md section 3).
    const double sum = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, n, 4096), 0.0,
        [&](const auto& r, double acc) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) acc += std::sqrt(table.squaredDistance[i * table.k]);
            return acc;
        },
        std::plus<double>());
    return sum / static_cast<double>(n);
}

}  // namespace lithoscan
