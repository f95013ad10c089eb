#include "synthetic/footprint.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lithoscan::synth {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Index of the lowest vertex (smallest y, then smallest x): where the Minkowski merge starts.
std::size_t lowest(const Footprint& p) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < p.size(); ++i) {
        if (p[i].y() < p[best].y() || (p[i].y() == p[best].y() && p[i].x() < p[best].x())) best = i;
    }
    return best;
}

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (a + t * ab - p).norm();
}

}  // namespace

Footprint convexHull2d(std::vector<Eigen::Vector2d> pts) {
    std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (pts.size() < 3) return pts;
    Footprint hull(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
        hull[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {
        while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
        hull[k++] = pts[i];
    }
    hull.resize(k - 1);
    return hull;
}

double footprintArea(const Footprint& p) {
    double twice = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) twice += cross(p[i], p[(i + 1) % p.size()]);
    return 0.5 * twice;
}

double footprintDistance(const Footprint& a, const Footprint& b) {
    if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
    // D = A + (-B), CCW (negation is a half turn, so -B stays counter-clockwise). The polygons
    // are apart by the distance from the origin to D.
    Footprint nb(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) nb[i] = -b[i];
    const std::size_t ia = lowest(a), ib = lowest(nb);
    const std::size_t n = a.size(), m = nb.size();
    Footprint d;
    d.reserve(n + m);
    std::size_t i = 0, j = 0;
    while (i < n || j < m) {
        d.push_back(a[(ia + i) % n] + nb[(ib + j) % m]);
        const Eigen::Vector2d ea = a[(ia + i + 1) % n] - a[(ia + i) % n];
        const Eigen::Vector2d eb = nb[(ib + j + 1) % m] - nb[(ib + j) % m];
        const double c = cross(ea, eb);
        if (j >= m || (i < n && c > 0.0)) {
            ++i;
        } else if (i >= n || c < 0.0) {
            ++j;
        } else {
            ++i;
            ++j;
        }
    }
    bool inside = true;
    double best = std::numeric_limits<double>::infinity();
    const Eigen::Vector2d origin = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < d.size(); ++k) {
        const Eigen::Vector2d& p = d[k];
        const Eigen::Vector2d& q = d[(k + 1) % d.size()];
        if (cross(p, q, origin) < 0.0) inside = false;
        best = std::min(best, segmentDistance(origin, p, q));
    }
    return inside ? 0.0 : best;
}

Footprint transformFootprint(const Footprint& polygon, double angle, const Eigen::Vector2d& offset) {
    const double c = std::cos(angle), s = std::sin(angle);
    Footprint out(polygon.size());
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Eigen::Vector2d& p = polygon[i];
        out[i] = Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y()) + offset;
    }
    return out;
}

}  // namespace lithoscan::synth
