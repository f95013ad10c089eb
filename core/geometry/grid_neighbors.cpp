#include "geometry/grid_neighbors.h"

#include "base/error.h"
#include "geometry/aabb.h"
#include "geometry/radix_sort.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace lithoscan {
namespace {

// Points a cell should hold on average. With k = 12 on a scan the 27 cells around a point then
// hold about 67 candidates and prove every row; at 3.5 a point, 2.5 % of the rows are left to
// the tree, at 2.5 half of them (1M points of a hand axe).
constexpr double kPointsPerCell = 5.0;
// Below this many points the k-d tree alone is as fast.
constexpr std::size_t kSmallestCloud = 512;
// Cells an axis at most: keys are 64-bit (three axes of 21 bits).
constexpr double kMostCellsPerAxis = double(1 << 20);

// The distance to the k-th nearest other point within a run of neighbouring indices: in a
// spatial order an upper bound of the true one, and close to it.
float kthDistanceInRun(std::span<const Eigen::Vector3f> pts, std::size_t i, std::size_t k) {
    const std::size_t half = 128;
    const std::size_t lo = i > half ? i - half : 0, hi = std::min(pts.size(), i + half + 1);
    std::vector<float> d2;
    d2.reserve(hi - lo);
    for (std::size_t j = lo; j < hi; ++j)
        if (j != i) d2.push_back(squaredDistanceAsSearched(pts[i], pts[j]));
    if (d2.size() < k) return 0.f;
    std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(k - 1), d2.end());
    return std::sqrt(d2[k - 1]);
}

// A first cell size: the median k-th neighbour distance over sampled runs.
double firstCellSize(std::span<const Eigen::Vector3f> pts, std::size_t k) {
    const std::size_t samples = std::min<std::size_t>(pts.size(), 257);
    std::vector<float> r(samples);
    for (std::size_t s = 0; s < samples; ++s) r[s] = kthDistanceInRun(pts, s * (pts.size() - 1) / (samples - 1), k);
    std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(samples / 2), r.end());
    return r[samples / 2];
}

struct Grid {
    double h = 0;                        // cell size
    Eigen::Vector3d lo;                  // the corner of cell (1, 1, 1); cells 0 and n-1 are padding
    std::uint64_t ny = 0, nz = 0;        // cells along y and z, padding included
    KeyedIndices points;                 // (cell key, point index), sorted by key
    std::vector<float> x, y, z;          // the points in that order, an array a coordinate (the
                                         // distances to a run of them are then vector operations)
    std::vector<std::uint64_t> cellKey;  // the occupied cells' keys, ascending
    std::vector<std::uint32_t> cellStart;  // cell c's points: [cellStart[c], cellStart[c + 1])

    // Cell coordinates of p along each axis, padding included (>= 1).
    Eigen::Vector3d cellOf(const Eigen::Vector3f& p) const {
        return ((p.cast<double>() - lo) / h).array().floor() + 1.0;
    }
};

// Sorts the points into cells of size h; false if the box is too many cells wide.
bool buildGrid(std::span<const Eigen::Vector3f> pts, const Aabb& box, double h, Grid& g) {
    const Eigen::Vector3d extent = box.size().cast<double>();
    if (!(h > 0.0) || (extent / h).maxCoeff() > kMostCellsPerAxis) return false;
    g.h = h;
    g.lo = box.min.cast<double>();
    const Eigen::Vector3d cells = (extent / h).array().floor() + 3.0;
    g.ny = static_cast<std::uint64_t>(cells.y());
    g.nz = static_cast<std::uint64_t>(cells.z());
    const double maxKey = cells.x() * cells.y() * cells.z();
    const int bits = static_cast<int>(std::ceil(std::log2(std::max(maxKey, 2.0))));
    const std::size_t n = pts.size();
    g.points.resize(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const Eigen::Vector3d c = g.cellOf(pts[i]);
            const auto key = (static_cast<std::uint64_t>(c.x()) * g.ny + static_cast<std::uint64_t>(c.y())) * g.nz +
                             static_cast<std::uint64_t>(c.z());
            g.points[i] = {key, static_cast<std::uint32_t>(i)};
        }
    });
    radixSortByKey(g.points, bits);
    g.cellKey.clear();
    g.cellStart.clear();
    for (std::size_t i = 0; i < n; ++i) {
        if (i == 0 || g.points[i].key != g.points[i - 1].key) {
            g.cellKey.push_back(g.points[i].key);
            g.cellStart.push_back(static_cast<std::uint32_t>(i));
        }
    }
    g.cellStart.push_back(static_cast<std::uint32_t>(n));
    return true;
}

// A candidate neighbour as one integer: the distance's bits above the index, so that
// candidates order by distance, ties by index (a row then does not depend on the order in
// which candidates come), with one integer comparison. Non-negative floats order as their bits.
using Candidate = std::uint64_t;
inline Candidate candidate(float d2, std::uint32_t index) {
    return std::uint64_t{std::bit_cast<std::uint32_t>(d2)} << 32 | index;
}
inline float distanceOf(Candidate c) { return std::bit_cast<float>(static_cast<std::uint32_t>(c >> 32)); }
inline std::uint32_t indexOf(Candidate c) { return static_cast<std::uint32_t>(c); }

// The k nearest of the `count` candidates at `c` to the front, in order.
void keepNearest(Candidate* c, std::size_t count, std::size_t k) {
    if (count <= 32) {
        for (std::size_t i = 1; i < count; ++i) {
            const Candidate v = c[i];
            std::size_t j = i;
            for (; j > 0 && v < c[j - 1]; --j) c[j] = c[j - 1];
            c[j] = v;
        }
        return;
    }
    std::nth_element(c, c + k - 1, c + count);
    std::sort(c, c + k - 1);
}

}  // namespace

std::vector<std::uint32_t> gridAllNeighbors(std::span<const Eigen::Vector3f> pts, NeighborTable& table,
                                            const Progress& progress) {
    const std::size_t n = pts.size(), k = table.k;
    std::vector<std::uint32_t> unresolved;
    auto everyPoint = [&] {
        unresolved.resize(n);
        for (std::size_t i = 0; i < n; ++i) unresolved[i] = static_cast<std::uint32_t>(i);
        return unresolved;
    };
    if (n < kSmallestCloud || k == 0 || k >= n) return everyPoint();
    if (table.index.size() != n * k || table.squaredDistance.size() != n * k)
        throw InvalidArgument("gridAllNeighbors: the table is not sized for these points");

    Aabb box;
    for (const auto& p : pts) {
        if (!p.allFinite()) return everyPoint();  // no cell for it: the tree's answer, whatever it is
        box.extend(p);
    }
    // Sort into cells, then correct the size until the cells hold about kPointsPerCell points
    // (on a surface a cell's count grows with the square of its size); a cloud in no spatial
    // order starts far too coarse and needs the corrections.
    Grid g;
    double h = 1.25 * firstCellSize(pts, k);
    for (int attempt = 0;; ++attempt) {
        if (!buildGrid(pts, box, h, g)) return everyPoint();
        const double perCell = double(n) / double(g.cellKey.size());
        if (attempt == 4 || (perCell > kPointsPerCell * 0.8 && perCell < kPointsPerCell * 1.25)) break;
        h *= std::sqrt(kPointsPerCell / perCell);
    }
    progress.throwIfCancelled();
    g.x.resize(n);
    g.y.resize(n);
    g.z.resize(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const Eigen::Vector3f& p = pts[g.points[i].index];
            g.x[i] = p.x();
            g.y[i] = p.y();
            g.z[i] = p.z();
        }
    });

    // The 27 cells around cell K are the nine runs of keys [K + offset, K + offset + 2].
    std::int64_t offset[9];
    for (int dx = -1, r = 0; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy, ++r)
            offset[r] = (dx * static_cast<std::int64_t>(g.ny) + dy) * static_cast<std::int64_t>(g.nz) - 1;
    std::swap(offset[0], offset[4]);  // the point's own run first: its place among the distances is then known
    // Rounding of cell coordinates: a point can sit this far on the wrong side of its cell's face.
    const double slack = 1e-4 * g.h + 4e-6 * static_cast<double>(box.size().maxCoeff());

    const std::size_t cells = g.cellKey.size();
    std::vector<std::uint8_t> proven(n, 0);
    const std::size_t chunk = 16384;
    for (std::size_t begin = 0; begin < cells; begin += chunk) {
        progress.throwIfCancelled();
        const std::size_t end = std::min(cells, begin + chunk);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, 256), [&](const auto& range) {
            std::size_t run[9];  // first cell at or after each run's start, moving with K
            for (int r = 0; r < 9; ++r) {
                const auto from = static_cast<std::uint64_t>(static_cast<std::int64_t>(g.cellKey[range.begin()]) + offset[r]);
                run[r] = static_cast<std::size_t>(std::lower_bound(g.cellKey.begin(), g.cellKey.end(), from) -
                                                  g.cellKey.begin());
            }
            std::vector<float> d2;  // distances to the 27 cells' points, in their order
            std::vector<Candidate> near;
            float guess = -1.f;  // the last point's k-th distance (its neighbours' are alike)
            for (std::size_t c = range.begin(); c != range.end(); ++c) {
                const auto K = static_cast<std::int64_t>(g.cellKey[c]);
                std::uint32_t spanBegin[9], spanEnd[9];
                std::size_t candidates = 0;
                for (int r = 0; r < 9; ++r) {
                    const auto first = static_cast<std::uint64_t>(K + offset[r]);
                    while (run[r] < cells && g.cellKey[run[r]] < first) ++run[r];
                    std::size_t last = run[r];
                    while (last < cells && g.cellKey[last] <= first + 2) ++last;
                    spanBegin[r] = g.cellStart[run[r]];
                    spanEnd[r] = g.cellStart[last];
                    candidates += spanEnd[r] - spanBegin[r];
                }
                d2.resize(candidates);
                near.resize(candidates);
                for (std::uint32_t s = g.cellStart[c]; s != g.cellStart[c + 1]; ++s) {
                    const Eigen::Vector3f q(g.x[s], g.y[s], g.z[s]);
                    std::size_t m = 0;
                    for (int r = 0; r < 9; ++r) {
                        const std::uint32_t b = spanBegin[r], e = spanEnd[r];
                        float* out = d2.data() + m;
                        // (dx^2 + dy^2) + dz^2: squaredDistanceAsSearched over three arrays, the tree's floats.
                        for (std::uint32_t j = b; j != e; ++j) {
                            const float dx = q.x() - g.x[j], dy = q.y() - g.y[j], dz = q.z() - g.z[j];
                            out[j - b] = dx * dx + dy * dy + dz * dz;
                        }
                        m += e - b;
                    }
                    d2[s - spanBegin[0]] = std::numeric_limits<float>::infinity();  // the point itself
                    // Keep the candidates within a guess of the k-th distance (a little beyond the
                    // last point's); if fewer than k are, every candidate. Exact either way: the
                    // k nearest are among any k or more nearest.
                    auto keepWithin = [&](float bound) {
                        std::size_t kept = 0, at = 0;
                        for (int r = 0; r < 9; ++r)
                            for (std::uint32_t j = spanBegin[r]; j != spanEnd[r]; ++j, ++at) {
                                near[kept] = candidate(d2[at], g.points[j].index);
                                kept += d2[at] <= bound;
                            }
                        return kept;
                    };
                    std::size_t kept = guess > 0.f ? keepWithin(guess * guess * 1.3f) : 0;
                    if (kept < k) kept = keepWithin(std::numeric_limits<float>::max());
                    guess = -1.f;
                    if (kept < k) continue;  // fewer than k other points in the 27 cells
                    keepNearest(near.data(), kept, k);
                    // Proven if no point outside the 27 cells can be nearer than the k-th.
                    const Eigen::Vector3d inCell = (q.cast<double>() - g.lo) / g.h - (g.cellOf(q).array() - 1.0).matrix();
                    const double margin =
                        g.h * (1.0 + std::min(inCell.minCoeff(), (Eigen::Vector3d::Ones() - inCell).minCoeff())) - slack;
                    const float reach = std::sqrt(distanceOf(near[k - 1]));
                    if (!(margin > 0.0) || double(reach) > margin) continue;
                    guess = reach;
                    const std::uint32_t i = g.points[s].index;
                    for (std::size_t t = 0; t < k; ++t) {
                        table.index[i * k + t] = indexOf(near[t]);
                        table.squaredDistance[i * k + t] = distanceOf(near[t]);
                    }
                    proven[i] = 1;
                }
            }
        });
        progress.report(static_cast<double>(end) / static_cast<double>(cells), "neighbours");
    }
    for (std::size_t i = 0; i < n; ++i)
        if (!proven[i]) unresolved.push_back(static_cast<std::uint32_t>(i));
    return unresolved;
}

}  // namespace lithoscan
