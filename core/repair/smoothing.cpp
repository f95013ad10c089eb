#include "repair/smoothing.h"

#include <algorithm>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace lithoscan {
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
    std::vector<std::vector<std::uint32_t>> nb(n);
    for (const Triangle& t : faces)
        for (int k = 0; k < 3; ++k) {
            nb[t[k]].push_back(t[(k + 1) % 3]);
            nb[t[k]].push_back(t[(k + 2) % 3]);
        }
    for (auto& v : nb) {
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
    }
    return nb;
}

void laplacianSmooth(std::vector<Eigen::Vector3f>& points, std::span<const Triangle> faces,
                     std::span<const std::uint8_t> free, int iterations, float lambda) {
    if (iterations <= 0) return;
    const auto nb = vertexNeighbours(points.size(), faces);
    std::vector<Eigen::Vector3f> next = points;
    for (int it = 0; it < iterations; ++it) {
        for (std::size_t v = 0; v < points.size(); ++v) {
            if (!free[v] || nb[v].empty()) continue;
            Eigen::Vector3f mean = Eigen::Vector3f::Zero();
            for (std::uint32_t w : nb[v]) mean += points[w];
            mean /= static_cast<float>(nb[v].size());
            next[v] = points[v] + lambda * (mean - points[v]);
        }
        keepUnfolded(points, next, faces, free);
        points.swap(next);
        for (std::size_t v = 0; v < points.size(); ++v) next[v] = points[v];
    }
}

bool fairBiLaplacian(std::vector<Eigen::Vector3f>& points, std::span<const Triangle> faces,
                     std::span<const std::uint8_t> free) {
    const std::size_t n = points.size();
    const auto nb = vertexNeighbours(n, faces);
    std::vector<int> unknown(n, -1);
    int nu = 0;
    for (std::size_t v = 0; v < n; ++v)
        if (free[v]) unknown[v] = nu++;
    if (nu == 0) return true;
    // Rows of L^2 for the free vertices: (L^2)_ij = sum_k L_ik L_kj with L = D - A.
    using Triplet = Eigen::Triplet<double>;
    std::vector<Triplet> a;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nu, 3);
    std::vector<std::pair<std::uint32_t, double>> row;
    for (std::size_t i = 0; i < n; ++i) {
        if (unknown[i] < 0) continue;
        row.clear();
        auto addL = [&](std::uint32_t k, double w) {  // w * row k of L
            row.emplace_back(k, w * static_cast<double>(nb[k].size()));
            for (std::uint32_t j : nb[k]) row.emplace_back(j, -w);
        };
        addL(static_cast<std::uint32_t>(i), static_cast<double>(nb[i].size()));
        for (std::uint32_t k : nb[i]) addL(k, -1.0);
        for (const auto& [j, w] : row) {
            if (unknown[j] >= 0) {
                a.emplace_back(unknown[i], unknown[j], w);
            } else {
                rhs.row(unknown[i]) -= w * points[j].cast<double>().transpose();
            }
        }
    }
    Eigen::SparseMatrix<double> m(nu, nu);
    m.setFromTriplets(a.begin(), a.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(m);
    if (solver.info() != Eigen::Success) return false;
    const Eigen::MatrixXd x = solver.solve(rhs);
    if (solver.info() != Eigen::Success || !x.allFinite()) return false;
    std::vector<Eigen::Vector3f> faired = points;
    for (std::size_t v = 0; v < n; ++v)
        if (unknown[v] >= 0) faired[v] = x.row(unknown[v]).transpose().cast<float>();
    keepUnfolded(points, faired, faces, free);
    points.swap(faired);
    return true;
}

}  // namespace lithoscan
