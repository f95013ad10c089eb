#include "reconstruction/local_delaunay.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace lithoscan::recon {

void tangentBasis(const Eigen::Vector3f& n, Eigen::Vector3f& u, Eigen::Vector3f& v) noexcept {
    // Cross with the axis least aligned with n: stable, and the same for the same n.
    const Eigen::Vector3f a = std::abs(n.x()) < 0.6f ? Eigen::Vector3f::UnitX()
                              : std::abs(n.y()) < 0.6f ? Eigen::Vector3f::UnitY()
                                                       : Eigen::Vector3f::UnitZ();
    u = n.cross(a).normalized();
    v = n.cross(u);
}

namespace {

struct Mapped {
    float x, y;        // inverted tangent-plane position (same direction from p as the mapped one)
    std::uint32_t id;  // index of the candidate; UINT32_MAX for p itself (the origin)
};

double cross(const Mapped& o, const Mapped& a, const Mapped& b) {
    return (double(a.x) - o.x) * (double(b.y) - o.y) - (double(a.y) - o.y) * (double(b.x) - o.x);
}

// Andrew's monotone chain; returns the hull counter-clockwise, collinear points left out.
void convexHull(std::vector<Mapped>& pts, std::vector<Mapped>& hull) {
    // Mostly k + 1 points (17 by default): insertion sort, the same order as any sort by this
    // strict order, without std::sort's set-up.
    auto before = [](const Mapped& a, const Mapped& b) {
        return a.x != b.x ? a.x < b.x : (a.y != b.y ? a.y < b.y : a.id < b.id);
    };
    if (pts.size() > 32) {
        std::sort(pts.begin(), pts.end(), before);  // a widened ring's candidates
    } else {
        for (std::size_t i = 1; i < pts.size(); ++i) {
            const Mapped m = pts[i];
            std::size_t j = i;
            for (; j > 0 && before(m, pts[j - 1]); --j) pts[j] = pts[j - 1];
            pts[j] = m;
        }
    }
    hull.clear();
    const std::size_t n = pts.size();
    if (n < 3) {
        hull = pts;
        return;
    }
    hull.resize(2 * n);
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
        hull[k++] = pts[i];
    }
    for (std::size_t i = n - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
        hull[k++] = pts[i - 1];
    }
    hull.resize(k - 1);
}

struct RingBuilder {
    std::vector<Mapped> pts, hull;
    std::vector<Eigen::Vector2f> mapped;  // tangent-plane positions (not inverted), by pts' order
    std::vector<std::uint32_t> ring;
    std::vector<std::uint8_t> open;
    std::vector<Neighbor> more;
    std::size_t widened = 0;  // rings built again from a wider search (MoreCandidates)

    // The ring of point i from its row of neighbours; where the row cannot prove it (an empty
    // circle of the ring reaches past the row's farthest point), from all points within the
    // reach that can.
    void build(std::size_t i, std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> normals,
               const NeighborTable& knn, std::span<const float> spacing, const LocalDelaunayOptions& o,
               const MoreCandidates* moreCandidates) {
        const float radius = o.mu * spacing[i];
        const auto nb = knn.neighbors(i);
        const auto d2 = knn.squaredDistances(i);
        const float reach = fromCandidates(i, points, normals, spacing, o, radius, nb.size(),
                                           [&](std::size_t j) { return std::pair{nb[j], d2[j]}; });
        const float farthest2 = d2.empty() ? 0.f : d2.back();
        if (!moreCandidates || reach * reach <= farthest2) return;
        (*moreCandidates)(i, reach, more);
        ++widened;
        fromCandidates(i, points, normals, spacing, o, radius, more.size(),
                       [&](std::size_t j) { return std::pair{more[j].index, more[j].squaredDistance}; });
    }

    // Builds the ring from candidates(j) = (index, squared distance), nearest first, and returns
    // how far from p a point could still change it: twice the largest circumradius of a closed
    // sector (a point farther than that lies in none of the ring's empty circles), or the sphere
    // of influence where a sector is open (a point inside the sphere could close it); never more
    // than the sphere's radius, outside of which no point counts.
    template <class Candidate>
    float fromCandidates(std::size_t i, std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> normals,
                         std::span<const float> spacing, const LocalDelaunayOptions& o, float radius, std::size_t count,
                         Candidate candidate) {
        ring.clear();
        open.clear();
        pts.clear();
        mapped.clear();
        const Eigen::Vector3f p = points[i];
        Eigen::Vector3f u, v;
        tangentBasis(normals[i], u, v);
        const float r2 = radius * radius;
        const float tiny2 = 1e-8f * spacing[i] * spacing[i];
        pts.push_back({0.f, 0.f, UINT32_MAX});
        for (std::size_t j = 0; j < count; ++j) {
            const auto [id, dist2] = candidate(j);
            if (dist2 > r2) break;  // rows are sorted: the rest is outside the sphere of influence
            if (dist2 <= tiny2) continue;
            const Eigen::Vector3f d = points[id] - p;
            const float tx = d.dot(u), ty = d.dot(v);
            const float t2 = tx * tx + ty * ty;
            if (t2 <= tiny2) continue;  // straight along the normal: no direction in the plane
            // Rotation onto the plane: same direction as the projection, same distance to p.
            const float scale = std::sqrt(dist2 / t2);
            const float mx = tx * scale, my = ty * scale;
            pts.push_back({mx / dist2, my / dist2, id});
        }
        if (pts.size() < 3) return radius;
        convexHull(pts, hull);
        // Rotate the hull so that it starts after the origin if the origin is on it.
        auto originIt = std::find_if(hull.begin(), hull.end(), [](const Mapped& m) { return m.id == UINT32_MAX; });
        const bool onBorder = originIt != hull.end();
        if (onBorder) std::rotate(hull.begin(), originIt + 1, hull.end());
        for (const Mapped& m : hull)
            if (m.id != UINT32_MAX) ring.push_back(m.id);
        const std::size_t n = ring.size();
        if (n < 2) {
            ring.clear();
            return radius;
        }
        // Hull order is counter-clockwise about the origin. A sector is open when it wraps over
        // the origin (p on the border) or is wider than the limit; the width test uses the
        // sine and cosine of the sector (cross and dot), no trigonometry.
        directions.clear();
        for (const Mapped& m : hull)
            if (m.id != UINT32_MAX) directions.emplace_back(m.x, m.y);
        float reach2 = 0.f;
        bool anyOpen = false;
        for (std::size_t h = 0; h < n; ++h) {
            const Eigen::Vector2f& a = directions[h];
            const Eigen::Vector2f& b = directions[(h + 1) % n];
            const float cross = a.x() * b.y() - a.y() * b.x();
            const float dot = a.dot(b);
            // cos(angle) < cosLimit without square roots; the limit is obtuse (cosLimit < 0).
            const bool wide = cross < 0.f ||
                              (cosLimit < 0.f ? dot < 0.f && dot * dot > cosLimit2 * a.squaredNorm() * b.squaredNorm()
                                              : dot < cosLimit * std::sqrt(a.squaredNorm() * b.squaredNorm()));
            const bool wrapsOverOrigin = onBorder && h == n - 1;
            const bool isOpen = wrapsOverOrigin || wide || n == 2;
            open.push_back(isOpen ? 1 : 0);
            anyOpen = anyOpen || isOpen;
            if (!isOpen) {
                // The empty circle through p, a and b, in inverted coordinates: the circle
                // through the origin maps to the line through a' and b', whose distance from the
                // origin is |a' x b'| / |a' - b'|; the circle's diameter is its inverse.
                const float chord2 = (a - b).squaredNorm();
                const float diameter2 = chord2 / (cross * cross);
                reach2 = std::max(reach2, diameter2);
            }
        }
        return anyOpen ? radius : std::min(radius, std::sqrt(reach2));
    }
    std::vector<Eigen::Vector2f> directions;
    float cosLimit = 0.f, cosLimit2 = 0.f;  // of the widest closed sector, and its square
};

}  // namespace

LocalRings computeLocalRings(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> normals,
                             const NeighborTable& knn, std::span<const float> spacing,
                             const LocalDelaunayOptions& options, const Progress& progress,
                             const MoreCandidates* moreCandidates, std::size_t* widened) {
    const std::size_t n = points.size();
    LocalRings rings;
    rings.offset.assign(n + 1, 0);
    if (n < 3 || knn.pointCount() != n) return rings;
    // Two passes over blocks: rings are built into per-block buffers, then concatenated in
    // block order so that the result does not depend on the thread count.
    const std::size_t block = 4096;
    const std::size_t blocks = (n + block - 1) / block;
    std::vector<std::vector<std::uint32_t>> blockRing(blocks);
    std::vector<std::vector<std::uint8_t>> blockOpen(blocks);
    std::atomic<std::size_t> widenedTotal{0};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
        RingBuilder b;
        b.cosLimit = std::cos(options.maxSectorDegrees * std::numbers::pi_v<float> / 180.f);
        b.cosLimit2 = b.cosLimit * b.cosLimit;
        for (std::size_t blk = r.begin(); blk != r.end(); ++blk) {
            if (progress.cancelled()) return;
            const std::size_t begin = blk * block, end = std::min(n, begin + block);
            auto& outRing = blockRing[blk];
            auto& outOpen = blockOpen[blk];
            outRing.reserve((end - begin) * 7);
            outOpen.reserve((end - begin) * 7);
            for (std::size_t i = begin; i < end; ++i) {
                b.build(i, points, normals, knn, spacing, options, moreCandidates);
                rings.offset[i + 1] = static_cast<std::uint32_t>(b.ring.size());
                outRing.insert(outRing.end(), b.ring.begin(), b.ring.end());
                outOpen.insert(outOpen.end(), b.open.begin(), b.open.end());
            }
        }
        widenedTotal += b.widened;
    });
    if (widened) *widened = widenedTotal;
    progress.throwIfCancelled();
    for (std::size_t i = 0; i < n; ++i) rings.offset[i + 1] += rings.offset[i];
    rings.neighbor.reserve(rings.offset[n]);
    rings.sectorOpen.reserve(rings.offset[n]);
    for (std::size_t blk = 0; blk < blocks; ++blk) {
        rings.neighbor.insert(rings.neighbor.end(), blockRing[blk].begin(), blockRing[blk].end());
        rings.sectorOpen.insert(rings.sectorOpen.end(), blockOpen[blk].begin(), blockOpen[blk].end());
        std::vector<std::uint32_t>().swap(blockRing[blk]);
        std::vector<std::uint8_t>().swap(blockOpen[blk]);
    }
    return rings;
}

}  // namespace lithoscan::recon
