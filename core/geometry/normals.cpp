#include "geometry/normals.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <vector>

#include <Eigen/Eigenvalues>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace lithoscan {
namespace {

// Smallest-eigenvalue eigenvector of the covariance of p's neighbourhood (p included).
Eigen::Vector3f pcaNormal(const PointCloud& c, std::size_t i, std::span<const std::uint32_t> nbrs) {
    Eigen::Vector3d mean = c.position(i).cast<double>();
    for (std::uint32_t j : nbrs) mean += c.position(j).cast<double>();
    mean /= static_cast<double>(nbrs.size() + 1);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    auto add = [&](std::size_t j) {
        const Eigen::Vector3d d = c.position(j).cast<double>() - mean;
        cov.noalias() += d * d.transpose();
    };
    add(i);
    for (std::uint32_t j : nbrs) add(j);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(cov);
    Eigen::Vector3f n = solver.eigenvectors().col(0).cast<float>();
    const float len = n.norm();
    return len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
}

bool allHeadsKnown(const PointCloud& c) {
    if (!c.hasHeads()) return false;
    return std::none_of(c.heads().begin(), c.heads().end(), [](Head h) { return h == Head::Unknown; });
}

// The normal at i carried to j by reflection in the plane that bisects the segment i-j. On a
// circular arc through both points this maps one normal exactly onto the other, so the rule
// stays right across the sharp margin of a blade, where the two sides' normals are more than
// 90 degrees apart and Hoppe's plain dot product would flip one side (after Koenig and
// Gumhold, "Consistent propagation of normal orientations in point clouds", VMV 2009).
Eigen::Vector3f carried(const PointCloud& c, std::size_t i, std::size_t j) {
    const Eigen::Vector3f ni = c.normal(i);
    Eigen::Vector3f e = c.position(j) - c.position(i);
    const float len = e.norm();
    if (len <= 0.f) return ni;
    e /= len;
    return ni - 2.f * ni.dot(e) * e;
}

// Prim's algorithm over the symmetrised kNN graph. `fixed` marks points whose sign is already
// right (by head); they seed the propagation. Components without a fixed point are seeded at
// their highest point with an upward normal.
void propagate(PointCloud& c, const NeighborTable& t, std::vector<char> fixed) {
    const std::size_t n = c.size();
    // Symmetric adjacency in CSR form: the kNN relation is not symmetric, and Hoppe's graph is.
    std::vector<std::uint32_t> degree(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t j : t.neighbors(i)) { ++degree[i]; ++degree[j]; }
    std::vector<std::uint64_t> start(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) start[i + 1] = start[i] + degree[i];
    std::vector<std::uint32_t> adj(start[n]);
    std::vector<std::uint64_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t j : t.neighbors(i)) {
            adj[fill[i]++] = j;
            adj[fill[j]++] = static_cast<std::uint32_t>(i);
        }

    std::vector<char> done(n, 0);
    using Item = std::pair<float, std::uint64_t>;  // (weight, (from << 32) | to)
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    auto visit = [&](std::uint32_t i) {
        done[i] = 1;
        for (std::uint64_t e = start[i]; e < start[i + 1]; ++e) {
            const std::uint32_t j = adj[e];
            if (done[j]) continue;
            const float w = 1.f - std::abs(carried(c, i, j).dot(c.normal(j)));
            heap.push({w, (static_cast<std::uint64_t>(i) << 32) | j});
        }
    };
    auto drain = [&] {
        while (!heap.empty()) {
            const auto [w, edge] = heap.top();
            heap.pop();
            const auto from = static_cast<std::uint32_t>(edge >> 32);
            const auto to = static_cast<std::uint32_t>(edge & 0xffffffffu);
            if (done[to]) continue;
            if (!fixed[to] && carried(c, from, to).dot(c.normal(to)) < 0.f) c.setNormal(to, -c.normal(to));
            visit(to);
        }
    };
    // Fixed points first, so that a head-oriented region decides the sign of its neighbours.
    for (std::size_t i = 0; i < n; ++i)
        if (fixed[i] && !done[i]) visit(static_cast<std::uint32_t>(i));
    drain();
    // Remaining components: seed at the highest point, normal up (outward for a closed body).
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return c.zs()[a] != c.zs()[b] ? c.zs()[a] > c.zs()[b] : a < b;
    });
    for (std::uint32_t seed : order) {
        if (done[seed]) continue;
        if (c.normal(seed).z() < 0.f) c.setNormal(seed, -c.normal(seed));
        visit(seed);
        drain();
    }
}

}  // namespace

void estimateNormals(PointCloud& cloud, const NormalOptions& options, const Progress& progress) {
    if (cloud.size() < 3) {
        cloud.enableNormals();
        for (std::size_t i = 0; i < cloud.size(); ++i) cloud.setNormal(i, Eigen::Vector3f::UnitZ());
        return;
    }
    const KnnIndex index(cloud);
    const NeighborTable table = index.allNeighbors(options.k, progress.sub(0.0, 0.5));
    estimateNormals(cloud, table, options, progress.sub(0.5, 1.0));
}

void estimateNormals(PointCloud& cloud, const NeighborTable& table, const NormalOptions& options,
                     const Progress& progress) {
    const std::size_t n = cloud.size();
    cloud.enableNormals();
    if (n < 3 || table.pointCount() != n) {
        if (table.pointCount() != n && n >= 3)
            throw InvalidArgument("estimateNormals: neighbour table is for another cloud");
        for (std::size_t i = 0; i < n; ++i) cloud.setNormal(i, Eigen::Vector3f::UnitZ());
        return;
    }
    const std::size_t k = std::min(options.k, table.k);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2048), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
            cloud.setNormal(i, pcaNormal(cloud, i, table.neighbors(i).first(k)));
    });
    progress.throwIfCancelled();
    progress.report(0.5, "normals");

    const bool byHead = options.orientation == NormalOrientation::ByHead ||
                        (options.orientation == NormalOrientation::Automatic && allHeadsKnown(cloud));
    std::vector<char> fixed(n, 0);
    if (byHead && cloud.hasHeads()) {
        for (std::size_t i = 0; i < n; ++i) {
            const Head h = cloud.head(i);
            if (h == Head::Unknown) continue;
            if (cloud.normal(i).dot(headViewDirection(h)) < 0.f) cloud.setNormal(i, -cloud.normal(i));
            fixed[i] = 1;
        }
    }
    const bool anyFree = std::find(fixed.begin(), fixed.end(), 0) != fixed.end();
    if (options.orientation != NormalOrientation::None && anyFree) propagate(cloud, table, std::move(fixed));
    progress.report(1.0, "normals");
}

void orientNormalsByPropagation(PointCloud& cloud, const NeighborTable& neighbors) {
    if (cloud.size() != neighbors.pointCount()) throw InvalidArgument("orientNormalsByPropagation: table size mismatch");
    propagate(cloud, neighbors, std::vector<char>(cloud.size(), 0));
}

}  // namespace lithoscan
