#include "synthetic/outline.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lithoscan::synth {

Polygon2 closedBSpline(const Polygon2& control, int samplesPerSpan) {
    const std::size_t n = control.size();
    Polygon2 curve;
    if (n < 3 || samplesPerSpan < 1) return curve;
    curve.reserve(n * static_cast<std::size_t>(samplesPerSpan));
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d& p0 = control[(i + n - 1) % n];
        const Eigen::Vector2d& p1 = control[i];
        const Eigen::Vector2d& p2 = control[(i + 1) % n];
        const Eigen::Vector2d& p3 = control[(i + 2) % n];
        for (int s = 0; s < samplesPerSpan; ++s) {
            const double u = static_cast<double>(s) / samplesPerSpan;
            const double u2 = u * u, u3 = u2 * u;
            // Uniform cubic B-spline basis functions.
            const double b0 = (1 - u) * (1 - u) * (1 - u) / 6.0;
            const double b1 = (3 * u3 - 6 * u2 + 4) / 6.0;
            const double b2 = (-3 * u3 + 3 * u2 + 3 * u + 1) / 6.0;
            const double b3 = u3 / 6.0;
            curve.push_back(b0 * p0 + b1 * p1 + b2 * p2 + b3 * p3);
        }
    }
    return curve;
}

double signedArea(const Polygon2& polygon) {
    double twice = 0.0;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d& a = polygon[i];
        const Eigen::Vector2d& b = polygon[(i + 1) % n];
        twice += a.x() * b.y() - a.y() * b.x();
    }
    return 0.5 * twice;
}

double perimeter(const Polygon2& polygon) {
    double total = 0.0;
    arcLengths(polygon, &total);
    return total;
}

Eigen::Vector2d areaCentroid(const Polygon2& polygon) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double twiceArea = 0.0;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d& a = polygon[i];
        const Eigen::Vector2d& b = polygon[(i + 1) % n];
        const double cross = a.x() * b.y() - a.y() * b.x();
        twiceArea += cross;
        sum += cross * (a + b);
    }
    if (std::abs(twiceArea) < 1e-300) return Eigen::Vector2d::Zero();
    return sum / (3.0 * twiceArea);
}

bool isStarShaped(const Polygon2& polygon, const Eigen::Vector2d& centre) {
    const std::size_t n = polygon.size();
    if (n < 3) return false;
    double turn = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d a = polygon[i] - centre;
        const Eigen::Vector2d b = polygon[(i + 1) % n] - centre;
        const double cross = a.x() * b.y() - a.y() * b.x();
        if (!(cross > 0.0)) return false;  // the ray sweeps backwards, or the centre is on the edge
        turn += std::atan2(cross, a.dot(b));
    }
    return std::abs(turn - 2.0 * std::numbers::pi) < 1e-6;
}

std::vector<double> arcLengths(const Polygon2& polygon, double* total) {
    const std::size_t n = polygon.size();
    std::vector<double> s(n, 0.0);
    double acc = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        s[i] = acc;
        acc += (polygon[(i + 1) % n] - polygon[i]).norm();
    }
    if (total) *total = acc;
    return s;
}

Polygon2 resampleByArcLength(const Polygon2& polygon, std::size_t n) {
    double total = 0.0;
    const std::vector<double> s = arcLengths(polygon, &total);
    const std::size_t m = polygon.size();
    Polygon2 out;
    if (m < 2 || n == 0) return out;
    out.reserve(n);
    std::size_t seg = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double target = total * static_cast<double>(k) / static_cast<double>(n);
        while (seg + 1 < m && s[seg + 1] <= target) ++seg;
        const double start = s[seg];
        const double length = (seg + 1 < m ? s[seg + 1] : total) - start;
        const double f = length > 0.0 ? (target - start) / length : 0.0;
        out.push_back(polygon[seg] + f * (polygon[(seg + 1) % m] - polygon[seg]));
    }
    return out;
}

void cutScallops(Polygon2& polygon, const std::vector<Scallop>& scallops) {
    if (scallops.empty()) return;
    double total = 0.0;
    const std::vector<double> s = arcLengths(polygon, &total);
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        double cut = 0.0;
        for (const Scallop& sc : scallops) {
            double along = std::abs(s[i] - sc.position);
            along = std::min(along, total - along);  // the outline is closed
            if (along >= sc.halfWidth) continue;
            const double c = std::cos(0.5 * std::numbers::pi * along / sc.halfWidth);
            cut += sc.depth * c * c;
        }
        const double r = polygon[i].norm();
        if (r > 0.0) polygon[i] *= std::max(0.2 * r, r - cut) / r;
    }
}

void perturbRadially(Polygon2& polygon, const std::vector<Harmonic>& harmonics) {
    for (Eigen::Vector2d& p : polygon) {
        const double theta = std::atan2(p.y(), p.x());
        double f = 1.0;
        for (const Harmonic& h : harmonics) f += h.amplitude * std::cos(h.order * theta + h.phase);
        p *= std::max(0.2, f);
    }
}

Eigen::Vector2d pointAtFraction(const Polygon2& equallySpaced, double t) {
    const std::size_t n = equallySpaced.size();
    double x = (t - std::floor(t)) * static_cast<double>(n);
    auto i = static_cast<std::size_t>(x);
    if (i >= n) i = n - 1;
    const double f = x - static_cast<double>(i);
    return (1.0 - f) * equallySpaced[i] + f * equallySpaced[(i + 1) % n];
}

}  // namespace lithoscan::synth
