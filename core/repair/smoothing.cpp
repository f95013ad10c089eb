#include "repair/smoothing.h"

#include <algorithm>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace lithoscan::repair {
namespace {

Eigen::Vector3f normalOf(const std::vector<Eigen::Vector3f>& p, const Triangle& t) {
    return (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
}

// Moves the free vertices from `before` towards `after` only as far as no face with a free
// vertex turns more than 90 degrees away from its normal in `before` (a step that would fold
// the patch, as the uniform Laplacian can near a concave corner of the border). Vertices of a
// folding face go back, and the check is repeated until nothing folds.
void keepUnfolded(const std::vector<Eigen::Vector3f>& before, std::vector<Eigen::Vector3f>& after,
                  std::span<const Triangle> faces, std::span<const std::uint8_t> free) {
    std::vector<std::uint32_t> moving;
    for (std::uint32_t f = 0; f < faces.size(); ++f) {
        const Triangle& t = faces[f];
        if (free[t[0]] || free[t[1]] || free[t[2]]) moving.push_back(f);
    }
    for (int pass = 0; pass < 16; ++pass) {
        bool folded = false;
        for (std::uint32_t f : moving) {
            const Triangle& t = faces[f];
            if (normalOf(before, t).dot(normalOf(after, t)) > 0.f) continue;
            for (std::uint32_t v : t)
                if (free[v] && after[v] != before[v]) after[v] = before[v], folded = true;
        }
        if (!folded) return;
    }
}

}  // namespace

std::vector<std::vector<std::uint32_t>> vertexNeighbours(std::size_t n, std::span<const Triangle> faces) {
    const Adjacency adj = adjacency(n, faces);
    std::vector<std::vector<std::uint32_t>> nb(n);
    for (std::size_t v = 0; v < n; ++v) nb[v].assign(adj.of(v).begin(), adj.of(v).end());
    return nb;
}

void laplacianSmooth(std::vector<Eigen::Vector3f>& points, std::span<const Triangle> faces,
                     std::span<const std::uint8_t> free, int iterations, float lambda) {
    if (iterations <= 0) return;
    laplacianSmooth(points, faces, adjacency(points.size(), faces), free, iterations, lambda);
}

void laplacianSmooth(std::vector<Eigen::Vector3f>& points, std::span<const Triangle> faces, const Adjacency& nb,
                     std::span<const std::uint8_t> free, int iterations, float lambda) {
    if (iterations <= 0) return;
    std::vector<Eigen::Vector3f> next = points;
    for (int it = 0; it < iterations; ++it) {
        for (std::size_t v = 0; v < points.size(); ++v) {
            const auto around = nb.of(v);
            if (!free[v] || around.empty()) continue;
            Eigen::Vector3f mean = Eigen::Vector3f::Zero();
            for (std::uint32_t w : around) mean += points[w];
            mean /= static_cast<float>(around.size());
            next[v] = points[v] + lambda * (mean - points[v]);
        }
        keepUnfolded(points, next, faces, free);
        points.swap(next);
        for (std::size_t v = 0; v < points.size(); ++v) next[v] = points[v];
    }
}

bool fairBiLaplacian(std::vector<Eigen::Vector3f>& points, std::span<const Triangle> faces,
                     std::span<const std::uint8_t> free, double screen) {
    return fairBiLaplacian(points, faces, adjacency(points.size(), faces), free, screen);
}

bool fairBiLaplacian(std::vector<Eigen::Vector3f>& points, std::span<const Triangle> faces, const Adjacency& nb,
                     std::span<const std::uint8_t> free, double screen) {
    const std::size_t n = points.size();
    std::vector<int> unknown(n, -1);
    int nu = 0;
    for (std::size_t v = 0; v < n; ++v)
        if (free[v]) unknown[v] = nu++;
    if (nu == 0) return true;
    // The upper triangle of L^2 over the free vertices, column by column: (L^2)_ij =
    // sum_k L_ik L_kj with L = D - A, i.e. row i of L^2 = deg(i) * row i of L - sum over
    // neighbours k of row k of L; L^2 is symmetric, so row i is column i, of which the
    // entries of rows up to i are kept. Each row is gathered in a dense accumulator (only its
    // touched entries are read and reset) and written straight into the compressed matrix.
    std::vector<double> acc(n, 0.0);
    std::vector<std::uint8_t> seen(n, 0);
    std::vector<std::uint32_t> touched;
    Eigen::SparseMatrix<double> upper(nu, nu);
    std::vector<int> outer(static_cast<std::size_t>(nu) + 1, 0), inner;
    std::vector<double> value;
    inner.reserve(static_cast<std::size_t>(nu) * 11);
    value.reserve(static_cast<std::size_t>(nu) * 11);
    Eigen::MatrixXd rhs(nu, 3);
    std::vector<std::pair<int, double>> row;
    for (std::size_t i = 0; i < n; ++i) {
        if (unknown[i] < 0) continue;
        touched.clear();
        auto add = [&](std::uint32_t j, double w) {
            if (!seen[j]) seen[j] = 1, touched.push_back(j);
            acc[j] += w;
        };
        auto addL = [&](std::uint32_t k, double w) {  // w * row k of L
            const auto around = nb.of(k);
            add(k, w * static_cast<double>(around.size()));
            for (std::uint32_t j : around) add(j, -w);
        };
        const auto around = nb.of(i);
        addL(static_cast<std::uint32_t>(i), static_cast<double>(around.size()));
        for (std::uint32_t k : around) addL(k, -1.0);
        row.clear();
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        for (std::uint32_t j : touched) {
            const double w = acc[j];
            acc[j] = 0.0;
            seen[j] = 0;
            if (unknown[j] < 0) b -= w * points[j].cast<double>();
            else if (unknown[j] <= unknown[i]) row.emplace_back(unknown[j], w);
        }
        // The screening term's share: screen * (x_i - x0_i) on the left, x0 the points as given.
        b += screen * points[i].cast<double>();
        rhs.row(unknown[i]) = b.transpose();
        std::sort(row.begin(), row.end());
        if (screen > 0)
            for (auto& [j, w] : row)
                if (j == unknown[i]) w += screen;
        for (const auto& [j, w] : row) inner.push_back(j), value.push_back(w);
        outer[static_cast<std::size_t>(unknown[i]) + 1] = static_cast<int>(inner.size());
    }
    upper.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
    std::copy(outer.begin(), outer.end(), upper.outerIndexPtr());
    std::copy(inner.begin(), inner.end(), upper.innerIndexPtr());
    std::copy(value.begin(), value.end(), upper.valuePtr());
    // The fill-reducing order (approximate minimum degree) from the symmetric view of the
    // upper triangle, and the system permuted by it, then factorised as it is. Eigen's
    // default path (AMD inside SimplicialLDLT) takes the full matrix, copies it into its
    // symmetric pattern and forms A + A^T of that before the AMD, each a fresh matrix: in a
    // new process their page faults cost more than the factorisation (Fig. 10 with fairing:
    // 490 faults in fillHoles before, 345 after; the largest hole's fairing, 680 unknowns,
    // 1.9 -> 1.5 ms warm). The same order: the bench's distance figures did not change.
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;  // the inverse permutation
    Eigen::AMDOrdering<int>()(upper.selfadjointView<Eigen::Upper>(), order);
    const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm = order.inverse();
    Eigen::SparseMatrix<double> permuted(nu, nu);
    permuted.selfadjointView<Eigen::Upper>() = upper.selfadjointView<Eigen::Upper>().twistedBy(perm);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>> solver(permuted);
    if (solver.info() != Eigen::Success) return false;
    const Eigen::MatrixXd x = perm.transpose() * solver.solve(perm * rhs);
    if (solver.info() != Eigen::Success || !x.allFinite()) return false;
    std::vector<Eigen::Vector3f> faired = points;
    for (std::size_t v = 0; v < n; ++v)
        if (unknown[v] >= 0) faired[v] = x.row(unknown[v]).transpose().cast<float>();
    keepUnfolded(points, faired, faces, free);
    points.swap(faired);
    return true;
}

Adjacency adjacency(std::size_t n, std::span<const Triangle> faces) {
    // Both directions of every edge, sorted and without repeats: a flat table, one
    // allocation per array instead of one per vertex.
    std::vector<std::uint64_t> pairs;
    pairs.reserve(6 * faces.size());
    for (const Triangle& t : faces)
        for (int k = 0; k < 3; ++k) {
            const std::uint64_t a = t[k], b = t[(k + 1) % 3];
            pairs.push_back(a << 32 | b);
            pairs.push_back(b << 32 | a);
        }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    Adjacency adj;
    adj.start.assign(n + 1, 0);
    adj.neighbour.resize(pairs.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        ++adj.start[(pairs[i] >> 32) + 1];
        adj.neighbour[i] = static_cast<std::uint32_t>(pairs[i] & 0xffffffffu);
    }
    for (std::size_t v = 0; v < n; ++v) adj.start[v + 1] += adj.start[v];
    return adj;
}

}  // namespace lithoscan::repair
