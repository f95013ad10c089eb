#include "synthetic/punched_holes.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Geometry>

#include "synthetic/random.h"

namespace lithoscan::synth {
namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

std::uint64_t key(std::uint32_t a, std::uint32_t b) { return (static_cast<std::uint64_t>(a) << 32) | b; }

// Half-edge a -> b to the face that runs it.
std::unordered_map<std::uint64_t, std::uint32_t> halfEdges(const std::vector<Triangle>& faces) {
    std::unordered_map<std::uint64_t, std::uint32_t> map;
    map.reserve(faces.size() * 3);
    for (std::uint32_t f = 0; f < faces.size(); ++f)
        for (int k = 0; k < 3; ++k) map[key(faces[f][k], faces[f][(k + 1) % 3])] = f;
    return map;
}

void shuffle(std::vector<std::uint64_t>& v, Rng& rng) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.below(i)]);
}

// Undirected edges (a < b) of a closed mesh, shuffled.
std::vector<std::uint64_t> shuffledEdges(const std::vector<Triangle>& faces, Rng& rng) {
    std::vector<std::uint64_t> edges;
    edges.reserve(faces.size() * 3 / 2);
    for (const Triangle& t : faces)
        for (int k = 0; k < 3; ++k)
            if (t[k] < t[(k + 1) % 3]) edges.push_back(key(t[k], t[(k + 1) % 3]));
    std::sort(edges.begin(), edges.end());
    shuffle(edges, rng);
    return edges;
}

Eigen::Vector3f normalOf(const PointCloud& p, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    return (p.position(b) - p.position(a)).cross(p.position(c) - p.position(a));
}

double smallestAngleDegrees(const PointCloud& p, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const std::uint32_t v[3] = {a, b, c};
    double smallest = 180;
    for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f u = p.position(v[(k + 1) % 3]) - p.position(v[k]);
        const Eigen::Vector3f w = p.position(v[(k + 2) % 3]) - p.position(v[k]);
        const double angle = std::atan2(u.cross(w).norm(), u.dot(w)) * 180.0 / std::numbers::pi;
        smallest = std::min(smallest, angle);
    }
    return smallest;
}

// Rounds of half-edge collapses b -> a on a closed mesh; unused vertices stay (compacted later).
void collapseEdges(IndexedMesh& m, const IrregularOptions& o, Rng& rng) {
    const double cosTurn = std::cos(o.maxCollapseNormalTurnDegrees * std::numbers::pi / 180.0);
    for (int round = 0; round < o.collapseRounds; ++round) {
        const std::size_t nv = m.vertices.size();
        std::vector<std::uint32_t> start(nv + 1, 0), fan(m.triangles.size() * 3);
        for (const Triangle& t : m.triangles)
            for (std::uint32_t v : t) ++start[v + 1];
        for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
        {
            std::vector<std::uint32_t> at(start.begin(), start.end() - 1);
            for (std::uint32_t f = 0; f < m.triangles.size(); ++f)
                for (std::uint32_t v : m.triangles[f]) fan[at[v]++] = f;
        }
        auto neighbours = [&](std::uint32_t v) {
            std::vector<std::uint32_t> n;
            for (std::uint32_t i = start[v]; i < start[v + 1]; ++i)
                for (std::uint32_t w : m.triangles[fan[i]])
                    if (w != v) n.push_back(w);
            std::sort(n.begin(), n.end());
            n.erase(std::unique(n.begin(), n.end()), n.end());
            return n;
        };
        std::vector<std::uint8_t> busy(nv, 0), dead(m.triangles.size(), 0);
        std::vector<std::uint32_t> into(nv, kNone);
        const std::vector<std::uint64_t> edges = shuffledEdges(m.triangles, rng);
        const auto wanted = static_cast<std::size_t>(o.collapseShare * static_cast<double>(nv));
        std::size_t done = 0;
        for (std::uint64_t e : edges) {
            if (done >= wanted) break;
            auto a = static_cast<std::uint32_t>(e >> 32), b = static_cast<std::uint32_t>(e);
            if (rng.chance(0.5)) std::swap(a, b);
            if (busy[a] || busy[b]) continue;
            const std::vector<std::uint32_t> na = neighbours(a), nb = neighbours(b);
            std::vector<std::uint32_t> common;
            std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
            if (common.size() != 2 || na.size() < 4 || nb.size() < 4) continue;  // the link condition
            bool ok = true;
            for (std::uint32_t i = start[b]; i < start[b + 1] && ok; ++i) {
                const Triangle& t = m.triangles[fan[i]];
                if (std::find(t.begin(), t.end(), a) != t.end()) continue;
                Triangle u = t;
                for (auto& v : u)
                    if (v == b) v = a;
                const Eigen::Vector3f n0 = normalOf(m.vertices, t[0], t[1], t[2]), n1 = normalOf(m.vertices, u[0], u[1], u[2]);
                ok = n0.dot(n1) > cosTurn * n0.norm() * n1.norm() &&
                     smallestAngleDegrees(m.vertices, u[0], u[1], u[2]) >= o.minCollapseAngleDegrees;
            }
            if (!ok) continue;
            for (std::uint32_t w : na) busy[w] = 1;
            for (std::uint32_t w : nb) busy[w] = 1;
            busy[a] = busy[b] = 1;
            for (std::uint32_t i = start[b]; i < start[b + 1]; ++i) {
                Triangle& t = m.triangles[fan[i]];
                if (std::find(t.begin(), t.end(), a) != t.end()) dead[fan[i]] = 1;
                else
                    for (auto& v : t)
                        if (v == b) v = a;
            }
            ++done;
        }
        std::vector<Triangle> faces;
        std::vector<std::int32_t> labels;
        for (std::uint32_t f = 0; f < m.triangles.size(); ++f)
            if (!dead[f]) {
                faces.push_back(m.triangles[f]);
                if (m.hasFaceLabels()) labels.push_back(m.faceLabels[f]);
            }
        m.triangles = std::move(faces);
        m.faceLabels = std::move(labels);
    }
    // Vertices no face uses any more go.
    std::vector<std::uint32_t> remap(m.vertices.size(), kNone), order;
    for (const Triangle& t : m.triangles)
        for (std::uint32_t v : t) remap[v] = 0;
    for (std::uint32_t v = 0; v < remap.size(); ++v)
        if (remap[v] != kNone) remap[v] = static_cast<std::uint32_t>(order.size()), order.push_back(v);
    m.vertices = m.vertices.select(order);
    for (Triangle& t : m.triangles)
        for (auto& v : t) v = remap[v];
}

}  // namespace

IndexedMesh makeIrregular(const IndexedMesh& closed, const IrregularOptions& o) {
    Rng rng(deriveSeed(o.seed, 17));
    IndexedMesh m = closed.clone();
    const bool labels = m.hasFaceLabels();
    collapseEdges(m, o, rng);
    // Splits: at most one split edge per face, both faces of it in two.
    {
        const auto he = halfEdges(m.triangles);
        const std::vector<std::uint64_t> edges = shuffledEdges(m.triangles, rng);
        std::vector<std::uint32_t> splitAt(m.triangles.size() * 3, kNone);  // per face corner k: the midpoint on edge k
        std::vector<std::uint8_t> busy(m.triangles.size(), 0);
        const auto wanted = static_cast<std::size_t>(o.splitShare * static_cast<double>(edges.size()));
        std::size_t done = 0;
        for (std::uint64_t e : edges) {
            if (done >= wanted) break;
            const auto a = static_cast<std::uint32_t>(e >> 32), b = static_cast<std::uint32_t>(e);
            const auto f = he.find(key(a, b)), g = he.find(key(b, a));
            if (f == he.end() || g == he.end() || busy[f->second] || busy[g->second]) continue;
            busy[f->second] = busy[g->second] = 1;
            const auto mid = static_cast<std::uint32_t>(m.vertices.size());
            const Eigen::Vector3f p = 0.5f * (m.vertices.position(a) + m.vertices.position(b));
            if (m.vertices.hasNormals()) {
                const Eigen::Vector3f n = m.vertices.normal(a) + m.vertices.normal(b);
                m.vertices.addPoint(p, n.squaredNorm() > 0 ? Eigen::Vector3f(n.normalized()) : n);
            } else {
                m.vertices.addPoint(p);
            }
            for (std::uint32_t face : {f->second, g->second})
                for (int k = 0; k < 3; ++k) {
                    const std::uint32_t x = m.triangles[face][k], y = m.triangles[face][(k + 1) % 3];
                    if ((x == a && y == b) || (x == b && y == a)) splitAt[face * 3 + k] = mid;
                }
            ++done;
        }
        std::vector<Triangle> faces;
        std::vector<std::int32_t> faceLabels;
        for (std::uint32_t f = 0; f < m.triangles.size(); ++f) {
            const Triangle t = m.triangles[f];
            int k = 0;
            while (k < 3 && splitAt[f * 3 + k] == kNone) ++k;
            if (k == 3) {
                faces.push_back(t);
                if (labels) faceLabels.push_back(m.faceLabels[f]);
                continue;
            }
            const std::uint32_t x = t[k], y = t[(k + 1) % 3], z = t[(k + 2) % 3], mid = splitAt[f * 3 + k];
            faces.push_back({x, mid, z});
            faces.push_back({mid, y, z});
            if (labels) faceLabels.insert(faceLabels.end(), 2, m.faceLabels[f]);
        }
        m.triangles = std::move(faces);
        m.faceLabels = std::move(faceLabels);
    }
    // Flips: at most one per face, where the two faces are nearly coplanar and the new ones
    // are no slivers.
    {
        auto he = halfEdges(m.triangles);
        const std::vector<std::uint64_t> edges = shuffledEdges(m.triangles, rng);
        std::vector<std::uint8_t> busy(m.triangles.size(), 0);
        const auto wanted = static_cast<std::size_t>(o.flipShare * static_cast<double>(edges.size()));
        const double cosDihedral = std::cos(o.maxFlipDihedralDegrees * std::numbers::pi / 180.0);
        std::size_t tried = 0;
        for (std::uint64_t e : edges) {
            if (tried++ >= wanted) break;
            const auto a = static_cast<std::uint32_t>(e >> 32), b = static_cast<std::uint32_t>(e);
            const auto fi = he.find(key(a, b)), gi = he.find(key(b, a));
            if (fi == he.end() || gi == he.end()) continue;
            const std::uint32_t f = fi->second, g = gi->second;
            if (busy[f] || busy[g]) continue;
            // f runs a -> b -> c, g runs b -> a -> d.
            auto third = [&](std::uint32_t face) {
                for (std::uint32_t v : m.triangles[face])
                    if (v != a && v != b) return v;
                return kNone;
            };
            const std::uint32_t c = third(f), d = third(g);
            if (c == kNone || d == kNone || c == d || he.count(key(c, d)) || he.count(key(d, c))) continue;
            const Eigen::Vector3f nf = normalOf(m.vertices, a, b, c), ng = normalOf(m.vertices, b, a, d);
            if (nf.dot(ng) < cosDihedral * nf.norm() * ng.norm()) continue;
            const Triangle t1{a, d, c}, t2{d, b, c};
            const Eigen::Vector3f n1 = normalOf(m.vertices, a, d, c), n2 = normalOf(m.vertices, d, b, c);
            if (n1.dot(nf) <= 0 || n2.dot(nf) <= 0) continue;
            if (smallestAngleDegrees(m.vertices, a, d, c) < o.minFlipAngleDegrees ||
                smallestAngleDegrees(m.vertices, d, b, c) < o.minFlipAngleDegrees)
                continue;
            busy[f] = busy[g] = 1;
            for (std::uint32_t face : {f, g})
                for (int k = 0; k < 3; ++k) he.erase(key(m.triangles[face][k], m.triangles[face][(k + 1) % 3]));
            m.triangles[f] = t1;
            m.triangles[g] = t2;
            for (std::uint32_t face : {f, g})
                for (int k = 0; k < 3; ++k) he[key(m.triangles[face][k], m.triangles[face][(k + 1) % 3])] = face;
        }
    }
    return m;
}

PunchedMesh punchHoles(const IndexedMesh& closed, const PunchOptions& o) {
    Rng rng(deriveSeed(o.seed, 23));
    const std::vector<Triangle>& faces = closed.triangles;
    const std::size_t nf = faces.size();
    const auto he = halfEdges(faces);
    // Faces across each edge (kNone on a border, which a closed mesh has not).
    std::vector<std::uint32_t> across(nf * 3, kNone);
    for (std::uint32_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            const auto it = he.find(key(faces[f][(k + 1) % 3], faces[f][k]));
            if (it != he.end()) across[f * 3 + k] = it->second;
        }
    // Vertex -> faces.
    std::vector<std::uint32_t> start(closed.vertices.size() + 1, 0), fan(nf * 3);
    for (const Triangle& t : faces)
        for (std::uint32_t v : t) ++start[v + 1];
    for (std::size_t v = 0; v < closed.vertices.size(); ++v) start[v + 1] += start[v];
    {
        std::vector<std::uint32_t> at(start.begin(), start.end() - 1);
        for (std::uint32_t f = 0; f < nf; ++f)
            for (std::uint32_t v : faces[f]) fan[at[v]++] = f;
    }
    const double cosTilt = std::cos(o.maxSeedTiltDegrees * std::numbers::pi / 180.0);
    std::vector<std::uint8_t> blocked(closed.vertices.size(), 0), removed(nf, 0), inRegion(nf, 0);
    auto available = [&](std::uint32_t f) {
        return !removed[f] && !blocked[faces[f][0]] && !blocked[faces[f][1]] && !blocked[faces[f][2]];
    };
    PunchedMesh out;
    std::vector<std::uint32_t> region, front;
    const double logMin = std::log(static_cast<double>(std::max<std::size_t>(1, o.minFaces)));
    const double logMax = std::log(static_cast<double>(std::max(o.minFaces, o.maxFaces)));
    const std::size_t maxTries = 50 * o.holes + 1000;
    for (std::size_t tries = 0; out.holeFaces.size() < o.holes && tries < maxTries; ++tries) {
        const auto target = static_cast<std::size_t>(std::lround(std::exp(rng.uniform(logMin, logMax))));
        const auto seedFace = static_cast<std::uint32_t>(rng.below(nf));
        if (!available(seedFace)) continue;
        if (o.maxSeedTiltDegrees > 0) {
            const Triangle& t = faces[seedFace];
            const Eigen::Vector3f n = normalOf(closed.vertices, t[0], t[1], t[2]).normalized();
            if (std::abs(n.z()) < cosTilt) continue;
        }
        region.clear();
        front.assign({seedFace});
        auto take = [&](std::uint32_t f) {
            inRegion[f] = 1;
            region.push_back(f);
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t g = across[f * 3 + k];
                if (g != kNone && !inRegion[g] && available(g)) front.push_back(g);
            }
        };
        while (region.size() < target && !front.empty()) {
            const std::size_t i = rng.chance(o.tendrils) ? front.size() - 1 : rng.below(front.size());
            const std::uint32_t f = front[i];
            front[i] = front.back();
            front.pop_back();
            if (!inRegion[f]) take(f);
        }
        // Notches of one face (two of its edges on the hole) are taken too, until none is left.
        for (bool changed = true; changed;) {
            changed = false;
            for (std::size_t i = 0; i < region.size(); ++i)
                for (int k = 0; k < 3; ++k) {
                    const std::uint32_t g = across[region[i] * 3 + k];
                    if (g == kNone || inRegion[g] || !available(g)) continue;
                    int inside = 0;
                    for (int j = 0; j < 3; ++j) inside += across[g * 3 + j] != kNone && inRegion[across[g * 3 + j]];
                    if (inside >= 2) take(g), changed = true;
                }
        }
        // A disc: its border half-edges form one simple loop (one out and one in per vertex).
        std::unordered_map<std::uint32_t, std::uint32_t> next;
        bool disc = region.size() < nf / 2;
        std::size_t borderEdges = 0;
        for (std::uint32_t f : region)
            for (int k = 0; k < 3 && disc; ++k) {
                const std::uint32_t g = across[f * 3 + k];
                if (g != kNone && inRegion[g]) continue;
                ++borderEdges;
                disc = next.emplace(faces[f][(k + 1) % 3], faces[f][k]).second;  // the remaining surface's border runs b -> a
            }
        if (disc && !next.empty()) {
            std::uint32_t v = next.begin()->first;
            std::size_t walked = 0;
            do {
                const auto it = next.find(v);
                if (it == next.end()) break;
                v = it->second;
                ++walked;
            } while (v != next.begin()->first && walked <= borderEdges);
            disc = walked == borderEdges && v == next.begin()->first;
        }
        if (disc) {
            for (std::uint32_t f : region) removed[f] = 1;
            // A ring of faces between holes: every vertex of a face touching the hole is blocked.
            for (std::uint32_t f : region)
                for (std::uint32_t v : faces[f])
                    for (std::uint32_t i = start[v]; i < start[v + 1]; ++i)
                        for (std::uint32_t w : faces[fan[i]]) blocked[w] = 1;
            out.holeFaces.push_back(region.size());
        }
        for (std::uint32_t f : region) inRegion[f] = 0;
    }
    // The mesh without the removed faces and the vertices only they used.
    std::vector<std::uint32_t> remap(closed.vertices.size(), kNone), order;
    for (std::uint32_t f = 0; f < nf; ++f)
        if (!removed[f])
            for (std::uint32_t v : faces[f])
                if (remap[v] == kNone) remap[v] = 0;
    for (std::uint32_t v = 0; v < remap.size(); ++v)
        if (remap[v] != kNone) remap[v] = static_cast<std::uint32_t>(order.size()), order.push_back(v);
    out.mesh.vertices = closed.vertices.select(order);
    for (std::uint32_t f = 0; f < nf; ++f) {
        if (removed[f]) continue;
        out.mesh.triangles.push_back({remap[faces[f][0]], remap[faces[f][1]], remap[faces[f][2]]});
        if (closed.hasFaceLabels()) out.mesh.faceLabels.push_back(closed.faceLabels[f]);
    }
    return out;
}

}  // namespace lithoscan::synth
