#include "repair/vertex_coupling.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace lithoscan::repair {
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

// The growing new point set of step (5), hashed in cells twice the sphere's radius: an
// open-addressing table of cells (linear probing), each the head of a list of points threaded
// through one array. No allocation per cell. A sphere of radius r about a candidate reaches
// at most two cells along each axis, the candidate's own and the nearer neighbour, so a test
// reads 8 cells (cells of size r would need 27).
class SphereRule {
public:
    SphereRule(float radius, std::size_t expected) : cell_(2 * radius), r2_(radius * radius) {
        std::size_t cap = 64;
        while (cap < expected) cap *= 2;
        key_.assign(cap, kEmpty);
        head_.assign(cap, kEnd);
        pts_.reserve(expected);
        next_.reserve(expected);
    }
    void add(const Eigen::Vector3f& p) {
        if (2 * (used_ + 1) > key_.size()) grow();
        const std::uint64_t k = key(cell(p.x()), cell(p.y()), cell(p.z()));
        const std::size_t s = slot(k);
        if (key_[s] == kEmpty) ++used_;
        key_[s] = k;
        next_.push_back(head_[s]);
        head_[s] = static_cast<std::uint32_t>(pts_.size());
        pts_.push_back(p);
    }
    bool empty(const Eigen::Vector3f& p) const {
        // Per axis: the own cell and the neighbour on the side of the cell's nearer face.
        std::int64_t c[3][2];
        for (int a = 0; a < 3; ++a) {
            const float x = p[a] / cell_;
            const float f = std::floor(x);
            c[a][0] = static_cast<std::int64_t>(f);
            c[a][1] = c[a][0] + (x - f < 0.5f ? -1 : 1);
        }
        for (int i = 0; i < 8; ++i) {
            const std::size_t s = slot(key(c[0][i & 1], c[1][(i >> 1) & 1], c[2][(i >> 2) & 1]));
            if (key_[s] == kEmpty) continue;
            for (std::uint32_t j = head_[s]; j != kEnd; j = next_[j])
                if ((pts_[j] - p).squaredNorm() < r2_) return false;
        }
        return true;
    }

private:
    static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
    static constexpr std::uint32_t kEnd = UINT32_MAX;
    std::int64_t cell(float x) const { return static_cast<std::int64_t>(std::floor(x / cell_)); }
    static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
        return (static_cast<std::uint64_t>(x & 0x1fffff) << 42) | (static_cast<std::uint64_t>(y & 0x1fffff) << 21) |
               static_cast<std::uint64_t>(z & 0x1fffff);
    }
    // The cell's slot, or the empty slot where it would go.
    std::size_t slot(std::uint64_t k) const {
        const std::size_t mask = key_.size() - 1;
        std::size_t s = static_cast<std::size_t>((k * 0x9e3779b97f4a7c15ull) >> 20) & mask;
        while (key_[s] != kEmpty && key_[s] != k) s = (s + 1) & mask;
        return s;
    }
    void grow() {
        std::vector<std::uint64_t> keys(2 * key_.size(), kEmpty);
        std::vector<std::uint32_t> heads(keys.size(), kEnd);
        keys.swap(key_);
        heads.swap(head_);
        for (std::size_t i = 0; i < keys.size(); ++i)
            if (keys[i] != kEmpty) {
                const std::size_t s = slot(keys[i]);
                key_[s] = keys[i];
                head_[s] = heads[i];
            }
    }
    float cell_, r2_;
    std::vector<std::uint64_t> key_;
    std::vector<std::uint32_t> head_, next_;
    std::vector<Eigen::Vector3f> pts_;
    std::size_t used_ = 0;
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

CouplingResult couplePoints(std::span<const Eigen::Vector3f> loop, const CouplingOptions& options,
                            std::span<const Eigen::Vector3f> normals) {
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
    SphereRule rule(options.sphereRadius * l, 4 * m);
    for (const auto& p : loop) rule.add(p);
    // Border edges longer than l (uneven borders: a mesh made elsewhere, edges collapsed beside
    // edges split) hold the rule's points every l / 2 along them too: a candidate on or next to
    // such an edge, half an edge from either end, is not kept. It would make a gap of three
    // vertices without area against the edge, which no face can close.
    for (std::size_t i = 0; i < m; ++i) {
        const Eigen::Vector3f a = loop[i], b = loop[(i + 1) % m];
        const float length = (b - a).norm();
        if (!(length > l)) continue;
        const int parts = static_cast<int>(std::ceil(length / (0.5f * l)));
        for (int t = 1; t < parts; ++t) rule.add(a + (b - a) * (static_cast<float>(t) / static_cast<float>(parts)));
    }
    // The loop's mean normal orients the border's normals (and gates them, couple_curve.h).
    const bool follow = options.curve.follow && normals.size() == m;
    std::vector<Eigen::Vector3f> smoothed;
    Eigen::Vector3f mean = plane.normal;
    if (follow) {
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        for (const auto& n : normals) sum += n;  // the surface's orientation, not the plane's
        mean = sum.squaredNorm() > 0 ? Eigen::Vector3f(sum.normalized()) : Eigen::Vector3f::Zero();
        smoothed.resize(m);
        smoothLoopNormals(normals, mean, smoothed);
    }
    const Eigen::Vector3f none = Eigen::Vector3f::Zero();
    const auto couples = vertexCouples(m, r.initial);
    r.couples = couples.size();
    for (const auto& [i, j] : couples) {
        const Eigen::Vector3f a = loop[i], b = loop[j];
        const CoupleCurve curve(a, follow ? smoothed[i] : none, b, follow ? smoothed[j] : none, mean, options.curve);
        const int k = static_cast<int>(std::ceil((b - a).norm() / l));  // equation (5)
        for (int t = 1; t < k; ++t) {
            const Eigen::Vector3f c = curve.at(static_cast<float>(t) / static_cast<float>(k));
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

}  // namespace lithoscan::repair
