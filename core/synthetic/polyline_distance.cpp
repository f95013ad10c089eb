#include "synthetic/polyline_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

namespace lithoscan::synth {
namespace {

double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return (a + t * ab - p).norm();
}

}  // namespace

PolylineDistance::PolylineDistance(Polygon2 closed, double cell, double cap)
    : points_(std::move(closed)), cap_(cap), cell_(cell) {
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::max());
    Eigen::Vector2d hi = -lo;
    for (const auto& p : points_) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    origin_ = lo - Eigen::Vector2d::Constant(cell_);
    nx_ = static_cast<int>(std::ceil((hi.x() - origin_.x()) / cell_)) + 1;
    ny_ = static_cast<int>(std::ceil((hi.y() - origin_.y()) / cell_)) + 1;
    const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
    const auto segments = static_cast<std::uint32_t>(points_.size());
    const double halfDiagonal = cell_ * std::sqrt(0.5);

    // Each cell's candidate list, computed independently (so in parallel) and then packed.
    std::vector<std::vector<std::uint32_t>> lists(cells);
    tbb::parallel_for(std::size_t(0), cells, [&](std::size_t c) {
        const int ix = static_cast<int>(c % static_cast<std::size_t>(nx_));
        const int iy = static_cast<int>(c / static_cast<std::size_t>(nx_));
        const Eigen::Vector2d centre = origin_ + cell_ * Eigen::Vector2d(ix + 0.5, iy + 0.5);
        std::vector<double> dist(segments);
        double best = std::numeric_limits<double>::max();
        for (std::uint32_t s = 0; s < segments; ++s) {
            dist[s] = segmentDistance(s, centre);
            best = std::min(best, dist[s]);
        }
        // A point of the cell is within halfDiagonal of the centre; if even its best possible
        // distance exceeds the cap, nothing in this cell needs a segment.
        if (best - halfDiagonal >= cap_) return;
        const double reach = best + 2.0 * halfDiagonal;
        for (std::uint32_t s = 0; s < segments; ++s) {
            if (dist[s] <= reach) lists[c].push_back(s);
        }
    });
    cellStart_.assign(cells + 1, 0);
    for (std::size_t c = 0; c < cells; ++c) cellStart_[c + 1] = cellStart_[c] + static_cast<std::uint32_t>(lists[c].size());
    candidates_.reserve(cellStart_[cells]);
    for (const auto& l : lists) candidates_.insert(candidates_.end(), l.begin(), l.end());
}

double PolylineDistance::segmentDistance(std::uint32_t s, const Eigen::Vector2d& p) const {
    const std::size_t n = points_.size();
    return pointSegmentDistance(p, points_[s], points_[(s + 1) % n]);
}

double PolylineDistance::bruteForce(const Eigen::Vector2d& p) const {
    double best = cap_;
    for (std::uint32_t s = 0; s < points_.size(); ++s) best = std::min(best, segmentDistance(s, p));
    return best;
}

double PolylineDistance::operator()(const Eigen::Vector2d& p) const {
    const double fx = (p.x() - origin_.x()) / cell_;
    const double fy = (p.y() - origin_.y()) / cell_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_)) return bruteForce(p);
    const std::size_t c = static_cast<std::size_t>(fy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(fx);
    double best = cap_;
    for (std::uint32_t k = cellStart_[c]; k < cellStart_[c + 1]; ++k) best = std::min(best, segmentDistance(candidates_[k], p));
    return best;
}

}  // namespace lithoscan::synth
