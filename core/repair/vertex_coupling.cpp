#include "repair/vertex_coupling.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <Eigen/Eigenvalues>

namespace lithoscan {
namespace {

// Even-odd point-in-polygon in the plane, with the polygon's edges bucketed in rows so that a
// query looks at the edges of its row only.
class PolygonTest {
public:
    PolygonTest(std::vector<Eigen::Vector2f> poly, float rowHeight) : poly_(std::move(poly)) {
        lo_ = poly_.front().y();
        float hi = lo_;
        for (const auto& p : poly_) lo_ = std::min(lo_, p.y()), hi = std::max(hi, p.y());
        h_ = std::max(rowHeight, (hi - lo_) / 4096.f + 1e-6f);
        rows_.resize(static_cast<std::size_t>((hi - lo_) / h_) + 1);
        for (std::uint32_t i = 0; i < poly_.size(); ++i) {
            const auto& a = poly_[i];
            const auto& b = poly_[(i + 1) % poly_.size()];
            const std::size_t r0 = row(std::min(a.y(), b.y())), r1 = row(std::max(a.y(), b.y()));
            for (std::size_t r = r0; r <= r1; ++r) rows_[r].push_back(i);
        }
    }
    bool inside(const Eigen::Vector2f& q) const {
        if (q.y() < lo_ || row(q.y()) >= rows_.size()) return false;
        bool in = false;
        for (std::uint32_t i : rows_[row(q.y())]) {
            const auto& a = poly_[i];
            const auto& b = poly_[(i + 1) % poly_.size()];
            if ((a.y() > q.y()) != (b.y() > q.y())) {
                const float x = a.x() + (q.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
                if (x > q.x()) in = !in;
            }
        }
        return in;
    }

private:
    std::size_t row(float y) const { return static_cast<std::size_t>(std::max(0.f, (y - lo_) / h_)); }
    std::vector<Eigen::Vector2f> poly_;
    std::vector<std::vector<std::uint32_t>> rows_;
    float lo_ = 0, h_ = 1;
};

// The growing new point set of step (5), hashed in cells of the sphere's radius.
class SphereRule {
public:
    explicit SphereRule(float radius) : r_(radius), r2_(radius * radius) {}
    void add(const Eigen::Vector3f& p) {
        cells_[key(cell(p.x()), cell(p.y()), cell(p.z()))].push_back(p);
    }
    bool empty(const Eigen::Vector3f& p) const {
        const std::int64_t cx = cell(p.x()), cy = cell(p.y()), cz = cell(p.z());
        for (std::int64_t dx = -1; dx <= 1; ++dx)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dz = -1; dz <= 1; ++dz) {
                    const auto it = cells_.find(key(cx + dx, cy + dy, cz + dz));
                    if (it == cells_.end()) continue;
                    for (const auto& q : it->second)
                        if ((q - p).squaredNorm() < r2_) return false;
                }
        return true;
    }

private:
    std::int64_t cell(float x) const { return static_cast<std::int64_t>(std::floor(x / r_)); }
    static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
        return (static_cast<std::uint64_t>(x & 0x1fffff) << 42) | (static_cast<std::uint64_t>(y & 0x1fffff) << 21) |
               static_cast<std::uint64_t>(z & 0x1fffff);
    }
    float r_, r2_;
    std::unordered_map<std::uint64_t, std::vector<Eigen::Vector3f>> cells_;
};

}  // namespace

FittedPlane fitPlane(std::span<const Eigen::Vector3f> points) {
    FittedPlane plane;
    if (points.empty()) return plane;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : points) c += p.cast<double>();
    c /= static_cast<double>(points.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : points) {
        const Eigen::Vector3d d = p.cast<double>() - c;
        cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending eigenvalues
    plane.centre = c.cast<float>();
    plane.normal = eig.eigenvectors().col(0).cast<float>().normalized();
    plane.u = eig.eigenvectors().col(2).cast<float>().normalized();
    plane.v = plane.normal.cross(plane.u).normalized();
    plane.rms = static_cast<float>(std::sqrt(std::max(0.0, eig.eigenvalues()(0)) / static_cast<double>(points.size())));
    return plane;
}

std::size_t initialPoint(std::span<const Eigen::Vector3f> loop) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : loop) c += p.cast<double>();
    c /= static_cast<double>(std::max<std::size_t>(1, loop.size()));
    std::size_t best = 0;
    double far = -1;
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const double d = (loop[i].cast<double>() - c).squaredNorm();
        if (d > far) far = d, best = i;
    }
    return best;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> vertexCouples(std::size_t m, std::size_t initial) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> couples;
    auto at = [&](std::size_t k) { return static_cast<std::uint32_t>((initial + k) % m); };
    auto add = [&](std::size_t i, std::size_t j) {
        if (j <= i + 1 || (i == 0 && j == m - 1)) return;  // neighbours: a border edge
        couples.emplace_back(at(i), at(j));
    };
    for (std::size_t i = 1; i < m - i; ++i) add(i, m - i);      // set 1
    for (std::size_t i = 0; i + 1 < m - i; ++i) add(i, m - 1 - i);  // set 2
    return couples;
}

CouplingResult couplePoints(std::span<const Eigen::Vector3f> loop, const CouplingOptions& options) {
    CouplingResult r;
    const std::size_t m = loop.size();
    if (m < 3) return r;
    double perimeter = 0;
    for (std::size_t i = 0; i < m; ++i) perimeter += (loop[(i + 1) % m] - loop[i]).norm();
    const float l = static_cast<float>(perimeter / static_cast<double>(m));
    r.meanEdgeLength = l;
    r.initial = initialPoint(loop);
    if (!(l > 0)) return r;
    const FittedPlane plane = fitPlane(loop);
    std::vector<Eigen::Vector2f> poly;
    poly.reserve(m);
    for (const auto& p : loop) poly.push_back(plane.project(p));
    const PolygonTest polygon(std::move(poly), l);
    SphereRule rule(options.sphereRadius * l);
    for (const auto& p : loop) rule.add(p);
    const auto couples = vertexCouples(m, r.initial);
    r.couples = couples.size();
    for (const auto& [i, j] : couples) {
        const Eigen::Vector3f a = loop[i], b = loop[j];
        const int k = static_cast<int>(std::ceil((b - a).norm() / l));  // equation (5)
        for (int t = 1; t < k; ++t) {
            const Eigen::Vector3f c = a + (b - a) * (static_cast<float>(t) / static_cast<float>(k));
            ++r.candidates;
            if (options.insideOnly && !polygon.inside(plane.project(c))) {
                ++r.outside;
                continue;
            }
            if (!rule.empty(c)) continue;
            rule.add(c);
            r.newPoints.push_back(c);
        }
    }
    return r;
}

}  // namespace lithoscan
