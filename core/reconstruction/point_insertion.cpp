#include "reconstruction/point_insertion.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/knn_index.h"

namespace lithoscan::recon {
namespace {

// A new face may turn from the face it comes from by at most 75 degrees (noise of half the
// spacing tilts a sample's faces by up to about 60); where the point stands past the edge it
// goes into, by 60 (at a blade's margin a steeper face would stand across the blade).
constexpr float kMinCosine = 0.26f, kMinCosinePastEdge = 0.5f;

// Where p projects in the plane of triangle (a, b, c): barycentric coordinates and the height.
struct Projection {
    Eigen::Vector3f bary;
    float height;
};

Projection project(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
    const Eigen::Vector3f n = (b - a).cross(c - a);
    const float n2 = n.squaredNorm();
    if (!(n2 > 0.f)) return {Eigen::Vector3f::Constant(-1.f), INFINITY};
    const float wa = (c - b).cross(p - b).dot(n) / n2;
    const float wb = (a - c).cross(p - c).dot(n) / n2;
    return {{wa, wb, 1.f - wa - wb}, std::abs((p - a).dot(n)) / std::sqrt(n2)};
}

}  // namespace

PointInsertionReport insertLeftOutPoints(std::span<const Eigen::Vector3f> points, const KnnIndex& index,
                                         std::span<const float> spacing, std::vector<Triangle>& faces,
                                         const PointInsertionOptions& o) {
    PointInsertionReport report;
    const std::size_t n = points.size();
    std::vector<std::uint8_t> used(n, 0);
    for (const Triangle& t : faces)
        for (std::uint32_t v : t) used[v] = 1;
    std::vector<std::uint32_t> left;
    for (std::uint32_t i = 0; i < n; ++i)
        if (!used[i]) left.push_back(i);
    report.leftOut = left.size();
    if (left.empty() || faces.empty()) {
        report.tooFar = left.size();
        return report;
    }
    // The used vertices nearest to each left-out point, from the index over all points (the
    // left-out ones are skipped; a point with no used vertex among its nearest 4k is too far).
    std::vector<std::vector<Neighbor>> near(left.size());
    {
        std::vector<Neighbor> found;
        for (std::size_t j = 0; j < left.size(); ++j) {
            index.knn(points[left[j]], 4 * o.nearestVertices, found);
            for (const Neighbor& nb : found)
                if (used[nb.index] && near[j].size() < o.nearestVertices) near[j].push_back(nb);
        }
    }
    // Faces about every vertex (CSR), and the faces made since about the vertices they touch.
    // A listed face is about v only while it still has v as a corner (a face split in place
    // keeps its index and loses one corner).
    std::vector<std::uint32_t> start(n + 1, 0), list(3 * faces.size());
    for (const Triangle& t : faces)
        for (std::uint32_t v : t) ++start[v + 1];
    for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
    {
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::uint32_t f = 0; f < faces.size(); ++f)
            for (std::uint32_t v : faces[f]) list[fill[v]++] = f;
    }
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> added;
    std::vector<std::uint32_t> fanScratch;
    auto fanOf = [&](std::uint32_t v) -> const std::vector<std::uint32_t>& {
        fanScratch.clear();
        auto has = [&](std::uint32_t f) {
            return f < faces.size() && (faces[f][0] == v || faces[f][1] == v || faces[f][2] == v);
        };
        for (std::uint32_t k = start[v]; k < start[v + 1]; ++k)
            if (has(list[k])) fanScratch.push_back(list[k]);
        if (auto it = added.find(v); it != added.end())
            for (std::uint32_t f : it->second)
                if (has(f) && std::find(fanScratch.begin(), fanScratch.end(), f) == fanScratch.end()) fanScratch.push_back(f);
        return fanScratch;
    };
    auto addFace = [&](const Triangle& t) {
        const std::uint32_t f = static_cast<std::uint32_t>(faces.size());
        faces.push_back(t);
        for (std::uint32_t v : t) added[v].push_back(f);
        return f;
    };
    std::vector<std::pair<std::uint32_t, Triangle>> undo;  // faces replaced while trying a corner
    auto replaceFace = [&](std::uint32_t f, const Triangle& t) {
        undo.emplace_back(f, faces[f]);
        faces[f] = t;
        for (std::uint32_t v : t) added[v].push_back(f);
    };
    // Lawson's flips about a new vertex p (Lawson 1977, as in incremental Delaunay insertion):
    // the edge a -> b opposite p in face (p, a, b) is flipped to p -> d, d the far corner of
    // the face across, where the two angles opposite the edge sum to more than 180 degrees;
    // a flip is taken only if p -> d is no edge yet and both new faces keep within 60 degrees
    // of the old ones' normals. Each flip offers the two new edges opposite p again.
    auto cornerAngle = [&](std::uint32_t at, std::uint32_t u, std::uint32_t v) {
        const Eigen::Vector3f x = points[u] - points[at], y = points[v] - points[at];
        return std::atan2(x.cross(y).norm(), x.dot(y));
    };
    auto normalOf = [&](const Triangle& t) {
        return Eigen::Vector3f((points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]));
    };
    std::vector<std::uint32_t> pending;
    auto legalize = [&](std::uint32_t p, std::initializer_list<std::uint32_t> first) {
        pending.assign(first.begin(), first.end());
        for (int flips = 0; !pending.empty() && flips < 32;) {
            const std::uint32_t f = pending.back();
            pending.pop_back();
            Triangle t = faces[f];
            while (t[0] != p) t = {t[1], t[2], t[0]};
            if (t[0] != p) continue;
            const std::uint32_t a = t[1], b = t[2];
            std::int64_t across = -1;
            std::uint32_t d = 0;
            for (std::uint32_t g : fanOf(a)) {
                const Triangle& u = faces[g];
                for (int k = 0; k < 3; ++k)
                    if (u[k] == b && u[(k + 1) % 3] == a) {
                        across = g;
                        d = u[(k + 2) % 3];
                    }
            }
            if (across < 0 || d == p) continue;
            if (cornerAngle(p, a, b) + cornerAngle(d, b, a) <= std::numbers::pi_v<float>) continue;
            bool exists = false;
            for (std::uint32_t g : fanOf(p))
                for (std::uint32_t v : faces[g]) exists = exists || v == d;
            if (exists) continue;
            const Triangle n1{p, a, d}, n2{p, d, b};
            const Eigen::Vector3f before = normalOf(t).normalized() + normalOf(faces[across]).normalized();
            const Eigen::Vector3f m1 = normalOf(n1), m2 = normalOf(n2);
            if (m1.dot(before) < 0.5f * m1.norm() * before.norm() || m2.dot(before) < 0.5f * m2.norm() * before.norm())
                continue;
            const std::uint32_t g = static_cast<std::uint32_t>(across);
            replaceFace(f, n1);
            replaceFace(g, n2);
            pending.push_back(f);
            pending.push_back(g);
            ++flips;
        }
    };
    // Insertions are tried: undone unless every face about p is proper (twice its area at least
    // 1 % of its longest edge squared) and turns from `reference` by no more than `cosine` allows.
    auto beginTry = [&] {
        undo.clear();
        return faces.size();
    };
    auto rollBack = [&](std::size_t facesBefore) {
        for (auto it = undo.rbegin(); it != undo.rend(); ++it) faces[it->first] = it->second;
        faces.resize(facesBefore);
    };
    auto properAround = [&](std::uint32_t p, const Eigen::Vector3f& reference, float cosine) {
        for (std::uint32_t g : fanOf(p)) {
            const Triangle& u = faces[g];
            const Eigen::Vector3f m = normalOf(u);
            const float longest = std::max({(points[u[1]] - points[u[0]]).squaredNorm(),
                                            (points[u[2]] - points[u[1]]).squaredNorm(),
                                            (points[u[0]] - points[u[2]]).squaredNorm()});
            if (m.norm() < 1e-2f * longest || m.dot(reference) < cosine * m.norm() * reference.norm()) return false;
        }
        return true;
    };
    for (std::size_t j = 0; j < left.size(); ++j) {
        const std::uint32_t p = left[j];
        const Eigen::Vector3f& q = points[p];
        // The face under p with the largest smallest share, among the faces about its nearest.
        std::int64_t best = -1;
        Projection bestProjection{};
        float bestMin = -INFINITY;
        for (const Neighbor& nb : near[j]) {
            for (std::uint32_t f : fanOf(nb.index)) {
                const Triangle& t = faces[f];
                const Projection pr = project(q, points[t[0]], points[t[1]], points[t[2]]);
                const float m = pr.bary.minCoeff();
                if (m > bestMin || (m == bestMin && pr.height < bestProjection.height)) {
                    best = f;
                    bestMin = m;
                    bestProjection = pr;
                }
            }
        }
        if (best < 0 || bestProjection.height > o.maxHeight * spacing[p]) {
            ++report.tooFar;
            continue;
        }
        const std::uint32_t f = static_cast<std::uint32_t>(best);
        const Triangle t = faces[f];
        const Eigen::Vector3f& w = bestProjection.bary;
        const bool nextToCorner = bestMin < o.minShare && bestMin > -0.1f && w.maxCoeff() > 1.f - 2.f * o.minShare;
        if (bestMin >= o.minShare || nextToCorner) {
            // Inside: three faces, each with p in place of one corner. Next to a corner (where a
            // noisy sample often projects just outside every face of a fan), two of them are
            // slivers that the flips turn into proper faces; that is tried, and undone unless
            // every face about p then is proper and faces as the face it came from.
            const std::size_t facesBefore = beginTry();
            const Eigen::Vector3f reference = normalOf(t);
            replaceFace(f, {p, t[1], t[2]});
            const std::uint32_t f2 = addFace({t[0], p, t[2]});
            const std::uint32_t f3 = addFace({t[0], t[1], p});
            legalize(p, {f, f2, f3});
            if (nextToCorner && !properAround(p, reference, kMinCosine)) {
                rollBack(facesBefore);
                ++report.noRoom;
                continue;
            }
            ++report.intoFaces;
            continue;
        }
        // Next to an edge (one share small, the others not): split the edge opposite the
        // corner whose share is smallest, on both of its faces.
        int corner = 0;
        w.minCoeff(&corner);
        const std::uint32_t a = t[(corner + 1) % 3], b = t[(corner + 2) % 3], c = t[corner];
        // A point may stand past the edge (a blade's outermost samples, beyond the edge that
        // joins its two faces' triangles) by up to half the face's height: the new faces then
        // reach out to it, and the tests below keep them facing as before.
        if (w[(corner + 1) % 3] < o.minShare || w[(corner + 2) % 3] < o.minShare || bestMin < -0.5f) {
            ++report.noRoom;  // next to a corner, or far outside every face
            continue;
        }
        // The face across a -> b runs b -> a.
        std::int64_t across = -1;
        for (std::uint32_t g : fanOf(a)) {
            if (g == f) continue;
            const Triangle& u = faces[g];
            for (int k = 0; k < 3; ++k)
                if (u[k] == b && u[(k + 1) % 3] == a) across = g;
        }
        // Split, flip, and keep it only if every face about p is proper and faces within
        // kMinCosine's angle of the faces it came from: a point past a blade's edge
        // (kMinCosinePastEdge) must not stand a face across the blade.
        const std::size_t facesBefore = beginTry();
        Eigen::Vector3f reference = normalOf(t).normalized();
        std::uint32_t g1i = 0, g2i = 0;
        if (across >= 0) {
            g1i = static_cast<std::uint32_t>(across);
            const Triangle u = faces[g1i];
            std::uint32_t d = u[0];
            for (std::uint32_t v : u)
                if (v != a && v != b) d = v;
            reference += normalOf(u).normalized();
            replaceFace(g1i, {b, p, d});
            g2i = addFace({p, a, d});
        }
        replaceFace(f, {a, p, c});
        const std::uint32_t f2i = addFace({p, b, c});
        if (across >= 0) legalize(p, {f, f2i, g1i, g2i});
        else legalize(p, {f, f2i});
        if (!properAround(p, reference, bestMin < 0.f ? kMinCosinePastEdge : kMinCosine)) {
            rollBack(facesBefore);
            ++report.noRoom;
            continue;
        }
        ++report.intoEdges;
    }
    return report;
}

}  // namespace lithoscan::recon
