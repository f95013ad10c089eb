#include "repair/patch_insertion.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Geometry>

#include "mesh/half_edge_table.h"
#include "mesh/loop_triangulation.h"

namespace lithoscan::repair {
namespace {

constexpr std::uint32_t kNoFace = UINT32_MAX;

// The patch being refined: the faces, a half-edge table over all of them (so that an edge of
// the mesh's faces about the hole is an edge too, and never made twice) and the stack of
// edges to test for a flip.
struct Patch {
    std::span<const Eigen::Vector3f> pts;
    // The points projected onto the hole's plane, when the patch is a plane triangulation
    // there (empty: work in space only). Then every split and flip keeps each face's turn in
    // the plane, so no face can fold over another, however curved the surface.
    std::span<const Eigen::Vector2f> uv;
    // Where to start a walk: per cell of `hint` (the points in the hole's plane), a face made
    // there lately (it may have been split or flipped since: still a face nearby).
    std::span<const Eigen::Vector2f> hint;
    float inverseCell = 0;
    HalfEdgeTable recent{64};
    std::vector<Triangle>& faces;
    std::size_t regionStart;
    const PatchInsertionOptions& o;
    HalfEdgeTable table;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> stack;
    std::size_t flips = 0, flipBudget = 0;
    // The point just put in, while its flips run: a flip then only needs the two edges of
    // the quad opposite it tested again (Lawson's insertion); kNoFace: all four.
    std::uint32_t apex = UINT32_MAX;

    Patch(std::span<const Eigen::Vector3f> p, std::span<const Eigen::Vector2f> plane, std::vector<Triangle>& f,
          std::size_t start, const PatchInsertionOptions& opt, std::size_t moreFaces)
        : pts(p), uv(opt.inPlane ? plane : std::span<const Eigen::Vector2f>()), hint(plane),
          inverseCell(opt.cell > 0 && !plane.empty() ? 1.f / static_cast<float>(opt.cell) : 0.f), faces(f),
          regionStart(start), o(opt), table(3 * (f.size() + moreFaces) + 64) {
        for (std::uint32_t i = 0; i < faces.size(); ++i) link(i);
    }

    Eigen::Vector3d at(std::uint32_t v) const { return pts[v].cast<double>(); }
    std::uint64_t cellOf(std::uint32_t v) const {
        const auto x = static_cast<std::int32_t>(std::floor(hint[v].x() * inverseCell));
        const auto y = static_cast<std::int32_t>(std::floor(hint[v].y() * inverseCell));
        return halfEdgeKey(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y));
    }
    Eigen::Vector3d normal(const Triangle& t) const { return (at(t[1]) - at(t[0])).cross(at(t[2]) - at(t[0])); }
    // The patch face running a -> b, or kNoFace (none, or one of the mesh's).
    std::uint32_t patchFace(std::uint32_t a, std::uint32_t b) const {
        const std::uint32_t* f = table.find(halfEdgeKey(a, b));
        return f && *f >= regionStart ? *f : kNoFace;
    }
    bool isEdge(std::uint32_t a, std::uint32_t b) const {
        return table.contains(halfEdgeKey(a, b)) || table.contains(halfEdgeKey(b, a));
    }
    void link(std::uint32_t f) {
        const Triangle& t = faces[f];
        for (int k = 0; k < 3; ++k) table.assign(halfEdgeKey(t[k], t[(k + 1) % 3]), f);
    }
    // Only the half-edges still f's (a flip hands one of them to the other face first).
    void unlink(std::uint32_t f) {
        const Triangle& t = faces[f];
        for (int k = 0; k < 3; ++k) {
            const std::uint64_t key = halfEdgeKey(t[k], t[(k + 1) % 3]);
            if (const std::uint32_t* at = table.find(key); at && *at == f) table.erase(key);
        }
    }
    void set(std::uint32_t f, const Triangle& t) {
        unlink(f);
        faces[f] = t;
        link(f);
    }
    std::uint32_t append(const Triangle& t) {
        faces.push_back(t);
        const auto f = static_cast<std::uint32_t>(faces.size() - 1);
        link(f);
        return f;
    }
    // Twice the signed area in the plane (positive: the patch's own turn).
    double turn(const Triangle& t) const {
        const Eigen::Vector2d a = uv[t[0]].cast<double>(), b = uv[t[1]].cast<double>(), c = uv[t[2]].cast<double>();
        return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    }
    // A new face may replace `parent`'s area: proper, and facing the same way (in the plane,
    // turning the patch's way, which no folded face does).
    bool fits(const Triangle& t, const Eigen::Vector3d& parent) const {
        if (!properFace(pts, t, o.minShape)) return false;
        return uv.empty() ? normal(t).dot(parent) > 0 : turn(t) > 0;
    }
};

// Barycentric coordinates of p's projection onto the plane of t (for t[0], t[1], t[2]).
Eigen::Vector3d barycentric(const Patch& P, const Triangle& t, const Eigen::Vector3d& p, std::uint32_t v) {
    if (!P.uv.empty()) {
        const Eigen::Vector2d a = P.uv[t[0]].cast<double>(), e1 = P.uv[t[1]].cast<double>() - a,
                              e2 = P.uv[t[2]].cast<double>() - a, d = P.uv[v].cast<double>() - a;
        const double den = e1.x() * e2.y() - e1.y() * e2.x();
        if (!(den > 0)) return {-1, -1, -1};
        const double bv = (d.x() * e2.y() - d.y() * e2.x()) / den, bw = (e1.x() * d.y() - e1.y() * d.x()) / den;
        return {1 - bv - bw, bv, bw};
    }
    const Eigen::Vector3d a = P.at(t[0]), e1 = P.at(t[1]) - a, e2 = P.at(t[2]) - a, d = p - a;
    const double d00 = e1.dot(e1), d01 = e1.dot(e2), d11 = e2.dot(e2), d20 = d.dot(e1), d21 = d.dot(e2);
    const double den = d00 * d11 - d01 * d01;
    if (!(den > 0)) return {-1, -1, -1};
    const double bv = (d11 * d20 - d01 * d21) / den, bw = (d00 * d21 - d01 * d20) / den;
    return {1 - bv - bw, bv, bw};
}

// Step 1: the patch face p lies over. The walk crosses the edge opposite the most negative
// coordinate until the projection is inside; it ends at the patch's border or after as many
// steps as there are faces (a walk on a curved patch can circle), and then every patch face
// is tried: of those p projects into, the one whose plane is nearest.
std::uint32_t locatePoint(const Patch& P, std::uint32_t v, std::uint32_t start) {
    const Eigen::Vector3d p = P.at(v);
    constexpr double kInside = -1e-9;
    std::uint32_t f = start;
    const std::size_t patchFaces = P.faces.size() - P.regionStart;
    for (std::size_t step = 0; f != kNoFace && step <= patchFaces; ++step) {
        const Triangle& t = P.faces[f];
        const Eigen::Vector3d w = barycentric(P, t, p, v);
        int k = 0;
        w.minCoeff(&k);
        if (w[k] >= kInside) {
            // Inside, and near this face rather than a part of the patch folded over it (a
            // patch round a thin margin): within the face's own size of its plane.
            const Eigen::Vector3d n = P.normal(t);
            const double height = std::abs((p - P.at(t[0])).dot(n)) / n.norm();
            const double size = std::max({(P.at(t[1]) - P.at(t[0])).norm(), (P.at(t[2]) - P.at(t[1])).norm(),
                                          (P.at(t[0]) - P.at(t[2])).norm()});
            if (!P.uv.empty() || height <= size) return f;
            break;
        }
        f = P.patchFace(t[(k + 2) % 3], t[(k + 1) % 3]);  // across the edge opposite t[k]
    }
    std::uint32_t best = kNoFace;
    double bestHeight = 0;
    for (std::uint32_t g = static_cast<std::uint32_t>(P.regionStart); g < P.faces.size(); ++g) {
        const Triangle& t = P.faces[g];
        if (barycentric(P, t, p, v).minCoeff() < kInside) continue;
        const Eigen::Vector3d n = P.normal(t);
        const double height = std::abs((p - P.at(t[0])).dot(n)) / n.norm();
        if (best == kNoFace || height < bestHeight) best = g, bestHeight = height;
    }
    return best;
}

// The edges of the quad about edge a-b to test again after a flip or split.
void push(Patch& P, std::uint32_t a, std::uint32_t b) { P.stack.emplace_back(a, b); }

// Step 3's test and flip of one edge a-b between two patch faces (a, b, c) and (b, a, d):
// to (a, d, c) and (d, b, c) when the angles at c and d sum to more than pi (the sum of
// their cotangents is negative), c-d is no edge yet, both new faces are proper, and they
// bend against each other no more than minFlipCos or the old pair did.
bool flipIfNotDelaunay(Patch& P, std::uint32_t a, std::uint32_t b) {
    const std::uint32_t f1 = P.patchFace(a, b), f2 = P.patchFace(b, a);
    if (f1 == kNoFace || f2 == kNoFace || f1 == f2) return false;
    auto third = [](const Triangle& t, std::uint32_t x, std::uint32_t y) {
        for (std::uint32_t v : t)
            if (v != x && v != y) return v;
        return x;
    };
    const std::uint32_t c = third(P.faces[f1], a, b), d = third(P.faces[f2], a, b);
    if (c == d) return false;
    // The angle test first: most edges tested are Delaunay already.
    const Eigen::Vector3d pa = P.at(a), pb = P.at(b), pc = P.at(c), pd = P.at(d);
    auto cot = [](const Eigen::Vector3d& u, const Eigen::Vector3d& v) { return u.dot(v) / u.cross(v).norm(); };
    if (!(cot(pa - pc, pb - pc) + cot(pa - pd, pb - pd) < -1e-9)) return false;
    if (P.isEdge(c, d)) return false;
    const Triangle t1{a, d, c}, t2{d, b, c};
    if (!properFace(P.pts, t1, P.o.minShape) || !properFace(P.pts, t2, P.o.minShape)) return false;
    const Eigen::Vector3d n1 = P.normal(P.faces[f1]).normalized(), n2 = P.normal(P.faces[f2]).normalized();
    const Eigen::Vector3d n3 = P.normal(t1).normalized(), n4 = P.normal(t2).normalized();
    const Eigen::Vector3d mean = n1 + n2;
    if (!P.uv.empty() && (P.turn(t1) <= 0 || P.turn(t2) <= 0)) return false;  // the quad is not convex in the plane
    if (n3.dot(mean) <= 0 || n4.dot(mean) <= 0) return false;
    if (P.uv.empty() && n3.dot(n4) < std::min(n1.dot(n2), P.o.minFlipCos)) return false;
    P.unlink(f1), P.unlink(f2);
    P.faces[f1] = t1, P.faces[f2] = t2;
    P.link(f1), P.link(f2);
    ++P.flips;
    if (P.apex == c) push(P, a, d), push(P, d, b);
    else if (P.apex == d) push(P, b, c), push(P, c, a);
    else push(P, a, d), push(P, d, b), push(P, b, c), push(P, c, a);
    return true;
}

// Step 3: flips from the stack until it is empty (or the budget, against a cycle that the
// bending rule could make on a curved patch, is spent).
void delaunayFlips(Patch& P) {
    while (!P.stack.empty()) {
        const auto [a, b] = P.stack.back();
        P.stack.pop_back();
        if (P.flips >= P.flipBudget) {
            P.stack.clear();
            return;
        }
        flipIfNotDelaunay(P, a, b);
    }
}

// Step 2: p (vertex index v) into face f: its edge x-y when p lies next to it and another
// patch face is across, else the face. Returns a face of the new fan (the next walk's
// start), or kNoFace when no split keeps the faces proper and unfolded.
std::uint32_t insertPoint(Patch& P, std::uint32_t f, std::uint32_t v) {
    const Eigen::Vector3d p = P.at(v);
    const Triangle t = P.faces[f];
    const Eigen::Vector3d w = barycentric(P, t, p, v);
    const Eigen::Vector3d nf = P.normal(t);
    int k = 0;
    w.minCoeff(&k);
    const std::uint32_t z = t[k], x = t[(k + 1) % 3], y = t[(k + 2) % 3];  // f runs x -> y -> z
    if (w[k] < P.o.edgeSplitBelow) {
        const std::uint32_t g = P.patchFace(y, x);
        if (g != kNoFace) {
            const Triangle u = P.faces[g];
            std::uint32_t q = u[0];
            for (std::uint32_t c : u)
                if (c != x && c != y) q = c;
            const Eigen::Vector3d ng = P.normal(u);
            const Triangle a1{x, v, z}, a2{v, y, z}, b1{y, v, q}, b2{v, x, q};
            if (P.fits(a1, nf) && P.fits(a2, nf) && P.fits(b1, ng) && P.fits(b2, ng)) {
                P.set(f, a1);
                P.set(g, b1);
                P.append(a2);
                const std::uint32_t last = P.append(b2);
                push(P, z, x), push(P, y, z), push(P, q, y), push(P, x, q);
                return last;
            }
        }
    }
    // Next to an edge no split may cross (the patch's border: the hole's edges), a point
    // nearer than minBorderGap to its line would make a sliver there whose normal is noise:
    // left out.
    if (P.o.minBorderGap > 0)
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t ex = t[(e + 1) % 3], ey = t[(e + 2) % 3];
            if (P.patchFace(ey, ex) != kNoFace) continue;
            if (w[e] > 0.5) continue;
            const Eigen::Vector3d along = P.at(ey) - P.at(ex);
            const double length = along.norm();
            if (length > 0 && along.cross(p - P.at(ex)).norm() / length < P.o.minBorderGap) return kNoFace;
        }
    const Triangle s1{t[0], t[1], v}, s2{t[1], t[2], v}, s3{t[2], t[0], v};
    if (!P.fits(s1, nf) || !P.fits(s2, nf) || !P.fits(s3, nf)) return kNoFace;
    P.set(f, s1);
    P.append(s2);
    const std::uint32_t last = P.append(s3);
    push(P, t[0], t[1]), push(P, t[1], t[2]), push(P, t[2], t[0]);
    return last;
}

}  // namespace

PatchInsertionReport insertIntoPatch(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector2f> plane,
                                     std::vector<Triangle>& faces, std::size_t regionStart,
                                     std::span<const std::uint32_t> insert, const PatchInsertionOptions& o) {
    PatchInsertionReport report;
    if (regionStart >= faces.size()) {
        report.skipped = insert.size();
        return report;
    }
    Patch P(points, plane, faces, regionStart, o, 2 * insert.size());
    // Each point adds two faces and a few flips; the budget only stops a cycle.
    P.flipBudget = 16 * (faces.size() - regionStart + 2 * insert.size()) + 64;
    // The closing's minimum-area faces are long and thin across a large hole: flipped to
    // Delaunay first, so that the walk crosses few of them and the splits start from fair faces.
    if (o.flipFirst)
        for (std::size_t f = regionStart; f < faces.size(); ++f)
            for (int k = 0; k < 3; ++k) push(P, faces[f][k], faces[f][(k + 1) % 3]);
    delaunayFlips(P);
    std::uint32_t start = static_cast<std::uint32_t>(regionStart);
    for (std::uint32_t v : insert) {
        if (P.inverseCell > 0)
            if (const std::uint32_t* near = P.recent.find(P.cellOf(v)); near && *near < faces.size()) start = *near;
        const std::uint32_t f = locatePoint(P, v, start);
        const std::uint32_t made = f == kNoFace ? kNoFace : insertPoint(P, f, v);
        if (made == kNoFace) {
            ++report.skipped;
            continue;
        }
        ++report.inserted;
        start = made;
        if (P.inverseCell > 0) P.recent.assign(P.cellOf(v), made);
        P.apex = v;
        delaunayFlips(P);
        P.apex = UINT32_MAX;
    }
    // A last pass over every inner edge: an edge a refused flip (a sliver, a bend) left
    // behind can be flippable now that its neighbours changed.
    for (std::size_t f = regionStart; f < faces.size(); ++f)
        for (int k = 0; k < 3; ++k) push(P, faces[f][k], faces[f][(k + 1) % 3]);
    delaunayFlips(P);
    report.flips = P.flips;
    return report;
}

}  // namespace lithoscan::repair
