#include "repair/self_intersection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Core>

namespace lithoscan::repair {
namespace {

using V = Eigen::Vector3d;

double orient(const V& a, const V& b, const V& c, const V& d) { return (b - a).cross(c - a).dot(d - a); }

// Does segment pq cross the inside of triangle abc (strictly, non-coplanar)?
bool segmentCrosses(const V& p, const V& q, const V& a, const V& b, const V& c, double eps) {
    const double o1 = orient(a, b, c, p), o2 = orient(a, b, c, q);
    if (!((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps))) return false;
    const double s1 = orient(p, q, a, b), s2 = orient(p, q, b, c), s3 = orient(p, q, c, a);
    return (s1 > eps && s2 > eps && s3 > eps) || (s1 < -eps && s2 < -eps && s3 < -eps);
}

using P2 = Eigen::Vector2d;
double cross2(const P2& a, const P2& b, const P2& c) {
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}
bool properCross2(const P2& a, const P2& b, const P2& c, const P2& d, double eps) {
    const double d1 = cross2(a, b, c), d2 = cross2(a, b, d), d3 = cross2(c, d, a), d4 = cross2(c, d, b);
    return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}
bool strictlyInside2(const P2& p, const P2& a, const P2& b, const P2& c, double eps) {
    const double s = cross2(a, b, c) > 0 ? 1.0 : -1.0;
    return s * cross2(a, b, p) > eps && s * cross2(b, c, p) > eps && s * cross2(c, a, p) > eps;
}

// The pair test. ta, tb: vertex ids; pa, pb: positions.
bool intersect(const std::array<std::uint32_t, 3>& ta, const std::array<V, 3>& pa,
               const std::array<std::uint32_t, 3>& tb, const std::array<V, 3>& pb) {
    int shared = 0;
    std::array<int, 3> sa{-1, -1, -1};  // for each vertex of a: its index in b, or -1
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (ta[i] == tb[j]) sa[i] = j, ++shared;
    if (shared == 3) return true;  // the same face twice
    double scale = 0;
    for (int i = 0; i < 3; ++i) scale = std::max({scale, (pa[i] - pa[(i + 1) % 3]).norm(), (pb[i] - pb[(i + 1) % 3]).norm()});
    const double eps3 = 1e-10 * scale * scale * scale, eps2 = 1e-10 * scale * scale;
    const V na = (pa[1] - pa[0]).cross(pa[2] - pa[0]);
    const double area = na.norm();
    bool coplanar = area > 0;
    for (int j = 0; j < 3 && coplanar; ++j)
        if (std::abs(orient(pa[0], pa[1], pa[2], pb[j])) > 1e-6 * area * scale) coplanar = false;
    if (coplanar) {
        int axis = 0;
        na.cwiseAbs().maxCoeff(&axis);
        auto flat = [&](const V& p) { return axis == 0 ? P2(p.y(), p.z()) : axis == 1 ? P2(p.z(), p.x()) : P2(p.x(), p.y()); };
        std::array<P2, 3> a2, b2;
        for (int i = 0; i < 3; ++i) a2[i] = flat(pa[i]), b2[i] = flat(pb[i]);
        if (shared == 2) {
            int i0 = -1, i1 = -1, ia = -1, ib = -1;
            for (int i = 0; i < 3; ++i) {
                if (sa[i] < 0) ia = i;
                else (i0 < 0 ? i0 : i1) = i;
            }
            for (int j = 0; j < 3; ++j)
                if (tb[j] != ta[i0] && tb[j] != ta[i1]) ib = j;
            // Folded over the shared edge: both third vertices on the same side of it.
            return cross2(a2[i0], a2[i1], a2[ia]) * cross2(a2[i0], a2[i1], b2[ib]) > eps2 * eps2;
        }
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                const bool touch = ta[i] == tb[j] || ta[i] == tb[(j + 1) % 3] || ta[(i + 1) % 3] == tb[j] ||
                                   ta[(i + 1) % 3] == tb[(j + 1) % 3];
                if (!touch && properCross2(a2[i], a2[(i + 1) % 3], b2[j], b2[(j + 1) % 3], eps2)) return true;
            }
        for (int i = 0; i < 3; ++i) {
            if (sa[i] < 0 && strictlyInside2(a2[i], b2[0], b2[1], b2[2], eps2)) return true;
        }
        for (int j = 0; j < 3; ++j) {
            const bool mine = tb[j] == ta[0] || tb[j] == ta[1] || tb[j] == ta[2];
            if (!mine && strictlyInside2(b2[j], a2[0], a2[1], a2[2], eps2)) return true;
        }
        return false;
    }
    if (shared == 2) return false;  // two planes meet in the shared edge only
    // Edges of one that cross the other; edges through a shared vertex cannot cross properly
    // except at that vertex, so they are skipped.
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        if (sa[i] >= 0 || sa[j] >= 0) continue;
        if (segmentCrosses(pa[i], pa[j], pb[0], pb[1], pb[2], eps3)) return true;
    }
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        const bool si = tb[i] == ta[0] || tb[i] == ta[1] || tb[i] == ta[2];
        const bool sj = tb[j] == ta[0] || tb[j] == ta[1] || tb[j] == ta[2];
        if (si || sj) continue;
        if (segmentCrosses(pb[i], pb[j], pa[0], pa[1], pa[2], eps3)) return true;
    }
    return false;
}

}  // namespace

bool facesIntersect(const std::array<std::uint32_t, 3>& a, const std::array<V, 3>& pa,
                    const std::array<std::uint32_t, 3>& b, const std::array<V, 3>& pb) {
    return intersect(a, pa, b, pb);
}

SelfIntersections findSelfIntersections(const IndexedMesh& mesh, std::span<const std::uint32_t> faces) {
    SelfIntersections out;
    const std::size_t nf = mesh.triangles.size();
    std::vector<std::uint32_t> query(faces.begin(), faces.end());
    if (query.empty()) {
        query.resize(nf);
        for (std::uint32_t f = 0; f < nf; ++f) query[f] = f;
    }
    if (query.empty()) return out;
    auto pos = [&](std::uint32_t v) -> V { return mesh.vertices.position(v).cast<double>(); };
    double edge = 0;
    for (std::uint32_t f : query) {
        const Triangle& t = mesh.triangles[f];
        edge += (pos(t[0]) - pos(t[1])).norm() + (pos(t[1]) - pos(t[2])).norm() + (pos(t[2]) - pos(t[0])).norm();
    }
    const double cell = std::max(1e-9, 2.0 * edge / (3.0 * static_cast<double>(query.size())));
    auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
        return (static_cast<std::uint64_t>(x & 0x1fffff) << 42) | (static_cast<std::uint64_t>(y & 0x1fffff) << 21) |
               static_cast<std::uint64_t>(z & 0x1fffff);
    };
    auto forCells = [&](std::uint32_t f, auto&& visit) {
        const Triangle& t = mesh.triangles[f];
        V lo = pos(t[0]), hi = lo;
        for (int k = 1; k < 3; ++k) lo = lo.cwiseMin(pos(t[k])), hi = hi.cwiseMax(pos(t[k]));
        for (std::int64_t x = std::int64_t(std::floor(lo.x() / cell)); x <= std::int64_t(std::floor(hi.x() / cell)); ++x)
            for (std::int64_t y = std::int64_t(std::floor(lo.y() / cell)); y <= std::int64_t(std::floor(hi.y() / cell)); ++y)
                for (std::int64_t z = std::int64_t(std::floor(lo.z() / cell)); z <= std::int64_t(std::floor(hi.z() / cell));
                     ++z)
                    visit(key(x, y, z));
    };
    std::unordered_set<std::uint64_t> marked;
    std::vector<std::uint8_t> isQuery(nf, 0);
    for (std::uint32_t f : query) {
        isQuery[f] = 1;
        forCells(f, [&](std::uint64_t k) { marked.insert(k); });
    }
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
    for (std::uint32_t f = 0; f < nf; ++f)
        forCells(f, [&](std::uint64_t k) {
            if (marked.count(k)) grid[k].push_back(f);
        });
    std::unordered_set<std::uint64_t> tested;
    for (std::uint32_t f : query) {
        const Triangle& t = mesh.triangles[f];
        const std::array<V, 3> pf{pos(t[0]), pos(t[1]), pos(t[2])};
        forCells(f, [&](std::uint64_t k) {
            for (std::uint32_t g : grid[k]) {
                if (g == f || (isQuery[g] && g < f)) continue;
                const std::uint64_t pair = (static_cast<std::uint64_t>(std::min(f, g)) << 32) | std::max(f, g);
                if (!tested.insert(pair).second) continue;
                const Triangle& u = mesh.triangles[g];
                const std::array<V, 3> pg{pos(u[0]), pos(u[1]), pos(u[2])};
                if (intersect(t, pf, u, pg)) {
                    ++out.pairs;
                    if (out.examples.size() < 8) out.examples.emplace_back(std::min(f, g), std::max(f, g));
                }
            }
        });
    }
    return out;
}

}  // namespace lithoscan::repair
