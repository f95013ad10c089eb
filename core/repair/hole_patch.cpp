#include "repair/hole_patch.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>

#include <Eigen/Geometry>

#include "base/error.h"
#include "geometry/knn_index.h"
#include "mesh/loop_triangulation.h"
#include "reconstruction/local_delaunay.h"
#include "reconstruction/triangle_assembly.h"
#include "repair/hole_crease.h"
#include "repair/patch_obstacles.h"
#include "repair/smoothing.h"

namespace lithoscan {
namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

// The hole and its surroundings in their own small index space.
struct Local {
    std::vector<Eigen::Vector3f> pts;
    std::vector<std::uint32_t> global;    // mesh vertex, or kNone for a new point
    std::vector<std::uint8_t> fillable;   // on the hole's border or new: patch faces may use it
    std::vector<Triangle> faces;          // oriented; the first `collar` are the mesh's
    std::size_t collar = 0;

    std::uint32_t add(const Eigen::Vector3f& p, std::uint32_t g, bool canFill) {
        pts.push_back(p);
        global.push_back(g);
        fillable.push_back(canFill ? 1 : 0);
        return static_cast<std::uint32_t>(pts.size() - 1);
    }
};

// Mesh vertex ids to local ones: open addressing (linear probing) in a table of at least
// twice the number of keys.
class FlatIndex {
public:
    explicit FlatIndex(std::size_t keys) {
        std::size_t cap = 16;
        while (cap < 2 * keys) cap *= 2;
        key_.assign(cap, kNone);
        value_.resize(cap);
    }
    // The value of g, inserting `value` when g is new; and whether it was.
    std::pair<std::uint32_t, bool> insert(std::uint32_t g, std::uint32_t value) {
        const std::size_t mask = key_.size() - 1;
        std::size_t s = (static_cast<std::size_t>(g) * 0x9e3779b97f4a7c15ull >> 32) & mask;
        while (key_[s] != kNone && key_[s] != g) s = (s + 1) & mask;
        if (key_[s] == g) return {value_[s], false};
        key_[s] = g;
        value_[s] = value;
        return {value, true};
    }

private:
    std::vector<std::uint32_t> key_, value_;
};

// Same cyclic order?
bool sameTurn(const Triangle& a, const Triangle& b) {
    for (int k = 0; k < 3; ++k)
        if (a[0] == b[k]) return a[1] == b[(k + 1) % 3];
    return true;
}


// Area-weighted normals from the local faces; zero for a vertex without faces.
std::vector<Eigen::Vector3f> faceNormals(const Local& local) {
    std::vector<Eigen::Vector3f> n(local.pts.size(), Eigen::Vector3f::Zero());
    for (const Triangle& t : local.faces) {
        const Eigen::Vector3f a = (local.pts[t[1]] - local.pts[t[0]]).cross(local.pts[t[2]] - local.pts[t[0]]);
        for (std::uint32_t v : t) n[v] += a;
    }
    for (auto& x : n)
        if (x.squaredNorm() > 0) x.normalize();
    return n;
}

// The normals the couple curves may follow (couple_curve.h): a vertex's area-weighted normal
// where every face about it turns less than `maxDegrees` from it, zero elsewhere. A vertex
// on a sharp crease (a hole reaching a thin blade's margin) has faces of both sides, and its
// mean normal lies between them, in neither face's tangent plane: a curve leaving it along
// that plane would bend off both faces.
std::vector<Eigen::Vector3f> coherentNormals(const Local& local, const std::vector<Eigen::Vector3f>& normal,
                                             float maxDegrees) {
    const float cosMax = std::cos(maxDegrees * 3.14159265f / 180.f);
    std::vector<Eigen::Vector3f> out = normal;
    for (const Triangle& t : local.faces) {
        Eigen::Vector3f a = (local.pts[t[1]] - local.pts[t[0]]).cross(local.pts[t[2]] - local.pts[t[0]]);
        if (a.squaredNorm() == 0) continue;
        a.normalize();
        for (std::uint32_t v : t)
            if (a.dot(normal[v]) < cosMax) out[v] = Eigen::Vector3f::Zero();
    }
    return out;
}

// The frames of a loop's vertices: the mean of the surface's normal at the vertex and the
// normal of the patch-to-be beside it (the plane through the border's tangent and the way
// into the hole, towards the new points nearby). Where the border runs along a sharp crease
// (a hole that reaches the margin of a thin blade) the surface left at a border vertex is the
// other face only, whose normal turns far from the patch: sectors measured about it would
// make the patch's triangles there overlap the other face's, and the rings would leave the
// strip along the crease open. The mean sees both sides unfolded; on a smooth border the two
// normals agree and the frame is the surface's.
void borderFrames(const Local& local, const std::vector<std::uint32_t>& loop, std::span<const Eigen::Vector3f> newPoints,
                  float l, const FittedPlane& plane, std::vector<Eigen::Vector3f>& frames) {
    const std::size_t m = loop.size();
    std::vector<Eigen::Vector3f> pos(m);
    for (std::size_t i = 0; i < m; ++i) pos[i] = local.pts[loop[i]];
    std::unique_ptr<KnnIndex> near;
    if (!newPoints.empty()) near = std::make_unique<KnnIndex>(newPoints);
    std::vector<Neighbor> found;
    for (std::size_t i = 0; i < m; ++i) {
        const Eigen::Vector3f p = pos[i];
        const Eigen::Vector3f t = (pos[(i + 1) % m] - pos[(i + m - 1) % m]).normalized();
        Eigen::Vector3f inward = plane.centre - p;
        if (near) {
            near->radius(p, 2.5f * l, found);
            if (!found.empty()) {
                Eigen::Vector3f mean = Eigen::Vector3f::Zero();
                for (const Neighbor& nb : found) mean += newPoints[nb.index];
                inward = mean / static_cast<float>(found.size()) - p;
            }
        }
        inward -= inward.dot(t) * t;
        Eigen::Vector3f side = t.cross(inward);  // the patch's normal, oriented like the surroundings
        Eigen::Vector3f& f = frames[loop[i]];
        if (side.squaredNorm() == 0) {
            if (f.squaredNorm() == 0) f = plane.normal;
            continue;
        }
        side.normalize();
        const Eigen::Vector3f sum = f + side;
        f = sum.squaredNorm() > 1e-6f ? sum.normalized() : side;
    }
}

// Faces about each vertex of a small face set, in CSR form (a counting sort: no hashing, no
// comparison sort).
struct Fans {
    std::vector<std::uint32_t> start, face;
    void build(std::size_t n, std::span<const Triangle> a, std::span<const Triangle> b = {}) {
        start.assign(n + 1, 0);
        for (const Triangle& t : a)
            for (std::uint32_t v : t) ++start[v + 1];
        for (const Triangle& t : b)
            for (std::uint32_t v : t) ++start[v + 1];
        for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
        face.resize(start[n]);
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        std::uint32_t f = 0;
        for (const Triangle& t : a) {
            for (std::uint32_t v : t) face[fill[v]++] = f;
            ++f;
        }
        for (const Triangle& t : b) {
            for (std::uint32_t v : t) face[fill[v]++] = f;
            ++f;
        }
    }
    std::span<const std::uint32_t> of(std::uint32_t v) const { return {face.data() + start[v], face.data() + start[v + 1]}; }
};

bool hasVertex(const Triangle& t, std::uint32_t v) { return t[0] == v || t[1] == v || t[2] == v; }
bool runs(const Triangle& t, std::uint32_t a, std::uint32_t b) {
    return (t[0] == a && t[1] == b) || (t[1] == a && t[2] == b) || (t[2] == a && t[0] == b);
}

// The border loops of the local mesh through patch vertices only (the hole's border and new
// points; the collar's outer border is none), as findHoles walks them (hole_detection.h): each
// step a -> b a half-edge no face runs while one runs b -> a, and where loops touch at a vertex
// the walk turns about it through its faces, so each loop is one gap's border. From the faces
// about each vertex of this small mesh, without a mesh copy or findHoles' border pass.
std::vector<std::vector<std::uint32_t>> innerLoops(const Local& local) {
    const std::size_t n = local.pts.size();
    Fans fans;
    fans.build(n, local.faces);
    auto faceWith = [&](std::uint32_t a, std::uint32_t b) -> std::int64_t {  // the face that runs a -> b
        for (std::uint32_t f : fans.of(a))
            if (runs(local.faces[f], a, b)) return f;
        return -1;
    };
    // Border half-edges (b, a) for a face's a -> b that no face runs back, at patch vertices a.
    std::vector<std::uint64_t> border;
    for (std::uint32_t a = 0; a < n; ++a) {
        if (!local.fillable[a]) continue;
        for (std::uint32_t f : fans.of(a)) {
            const Triangle& t = local.faces[f];
            std::uint32_t b = a;
            for (int k = 0; k < 3; ++k)
                if (t[k] == a) b = t[(k + 1) % 3];
            if (b != a && faceWith(b, a) < 0) border.push_back((static_cast<std::uint64_t>(b) << 32) | a);
        }
    }
    std::sort(border.begin(), border.end());
    border.erase(std::unique(border.begin(), border.end()), border.end());
    auto indexOf = [&](std::uint32_t a, std::uint32_t b) -> std::size_t {
        const std::uint64_t k = (static_cast<std::uint64_t>(a) << 32) | b;
        const auto it = std::lower_bound(border.begin(), border.end(), k);
        return it != border.end() && *it == k ? static_cast<std::size_t>(it - border.begin()) : border.size();
    };
    // The border half-edge that follows p -> q: turn about q through its faces.
    auto next = [&](std::uint32_t p, std::uint32_t q) -> std::int64_t {
        std::int64_t f = faceWith(q, p);
        const std::size_t guard = fans.of(q).size();
        for (std::size_t step = 0; f >= 0 && step <= guard; ++step) {
            const Triangle& t = local.faces[static_cast<std::size_t>(f)];
            std::uint32_t x = 0;
            for (int k = 0; k < 3; ++k)
                if (t[k] == q) x = t[(k + 2) % 3];  // the face runs q -> p -> x
            const std::int64_t g = faceWith(q, x);
            if (g < 0) return indexOf(q, x) < border.size() ? std::int64_t(x) : -1;
            f = g;
        }
        return -1;
    };
    std::vector<std::uint8_t> used(border.size(), 0);
    std::vector<std::vector<std::uint32_t>> loops;
    std::vector<std::uint32_t> loop;
    for (std::size_t e = 0; e < border.size(); ++e) {
        if (used[e]) continue;
        const auto s0 = static_cast<std::uint32_t>(border[e] >> 32), s1 = static_cast<std::uint32_t>(border[e]);
        loop.assign({s0});
        used[e] = 1;
        std::uint32_t p = s0, q = s1;
        bool ok = true;
        while (q != s0 && ok) {
            if (loop.size() > border.size() || !local.fillable[q]) {
                ok = false;
                break;
            }
            loop.push_back(q);
            const std::int64_t w = next(p, q);
            const std::size_t i = w < 0 ? border.size() : indexOf(q, static_cast<std::uint32_t>(w));
            if (i >= border.size() || used[i]) {
                ok = false;
                break;
            }
            used[i] = 1;
            p = q;
            q = static_cast<std::uint32_t>(w);
        }
        if (ok && loop.size() >= 3) loops.push_back(loop);
    }
    return loops;
}

// The faces of the assembly that are new, turned to agree with the existing faces they join,
// and without any that would give an edge a third face or run a half-edge twice.
std::vector<Triangle> newFaces(const Local& local, std::vector<Triangle> all, double minShape) {
    // Everything by the faces about each vertex (these sets are small, and sorting or hashing
    // their edges cost more than the triangulation).
    const std::size_t n = local.pts.size();
    const std::span<const Triangle> before(local.faces);
    Fans fans;
    fans.build(n, before);
    auto existingFace = [&](const Triangle& t) -> std::int64_t {
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return -1;
        for (std::uint32_t f : fans.of(t[0]))
            if (hasVertex(before[f], t[1]) && hasVertex(before[f], t[2])) return f;
        return -1;
    };
    std::vector<std::int64_t> old(all.size());
    for (std::uint32_t f = 0; f < all.size(); ++f) old[f] = existingFace(all[f]);
    // Components of the assembly's faces across edges of two faces.
    Fans allFans;
    allFans.build(n, all);
    std::vector<std::uint32_t> parent(all.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (std::uint32_t f = 0; f < all.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = all[f][k], b = all[f][(k + 1) % 3];
            std::uint32_t other = UINT32_MAX, count = 0;
            for (std::uint32_t g : allFans.of(a))
                if (g != f && hasVertex(all[g], b)) other = g, ++count;
            if (count == 1 && other > f) parent[find(f)] = find(other);
        }
    std::vector<long> vote(all.size(), 0);  // per component root: agreeing minus disagreeing old faces
    for (std::uint32_t f = 0; f < all.size(); ++f)
        if (old[f] >= 0) vote[find(f)] += sameTurn(all[f], before[static_cast<std::size_t>(old[f])]) ? 1 : -1;
    std::vector<Triangle> fresh;
    for (std::uint32_t f = 0; f < all.size(); ++f) {
        if (old[f] >= 0) continue;
        Triangle t = all[f];
        if (!local.fillable[t[0]] || !local.fillable[t[1]] || !local.fillable[t[2]]) continue;
        // A face without area against its edges is never emitted: its gap goes to the closing.
        if (!properFace(local.pts, t, minShape)) continue;
        const long v = vote[find(f)];
        if (v == 0) continue;  // joins no existing face: an island
        if (v < 0) std::swap(t[1], t[2]);
        fresh.push_back(t);
    }
    // Half-edges and edges over the old faces and the new: drop new faces on a fault.
    Fans both;
    both.build(n, before, fresh);
    auto faceOf = [&](std::uint32_t g) -> const Triangle& { return g < before.size() ? before[g] : fresh[g - before.size()]; };
    auto faulty = [&](const Triangle& t) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = t[k], b = t[(k + 1) % 3];
            if (a == b) return true;
            std::size_t directed = 0, undirected = 0;
            for (std::uint32_t g : both.of(a)) {
                const Triangle& u = faceOf(g);
                if (!hasVertex(u, b)) continue;
                ++undirected;
                if (runs(u, a, b)) ++directed;
            }
            if (directed > 1 || undirected > 2) return true;
        }
        return false;
    };
    std::vector<Triangle> kept;
    for (const Triangle& t : fresh)
        if (!faulty(t)) kept.push_back(t);
    return kept;
}

// The faces (loop[i], loop[i + 1], apex), turned to run against the faces beside the loop,
// appended when every one is proper, none turns from the face beside it by more than
// acos(minCos), and (with `normals`) each faces the way the surface does at its loop vertices.
bool fanTo(Local& local, std::vector<std::uint32_t> loop, std::uint32_t apex, double minShape, float minCos,
           const std::vector<Eigen::Vector3f>* normals = nullptr) {
    const std::size_t m = loop.size();
    if (m < 3) return false;
    // The faces beside the loop, each loop edge's: the fan runs against them.
    std::vector<std::int64_t> beside(m, -1);
    std::size_t forward = 0, backward = 0;
    for (std::size_t i = 0; i < m; ++i) {
        const std::uint32_t a = loop[i], b = loop[(i + 1) % m];
        for (std::size_t f = 0; f < local.faces.size(); ++f) {
            const Triangle& t = local.faces[f];
            for (int k = 0; k < 3; ++k) {
                if (t[k] == b && t[(k + 1) % 3] == a) ++forward, beside[i] = static_cast<std::int64_t>(f);
                if (t[k] == a && t[(k + 1) % 3] == b) ++backward, beside[i] = static_cast<std::int64_t>(f);
            }
        }
    }
    if (backward > forward) {
        std::reverse(loop.begin(), loop.end());
        std::reverse(beside.begin(), beside.end() - 1);  // edge i now runs loop[i] -> loop[i + 1]
    }
    std::vector<Triangle> fan;
    for (std::size_t i = 0; i < m; ++i) {
        const Triangle t{loop[i], loop[(i + 1) % m], apex};
        if (!properFace(local.pts, t, minShape)) return false;
        const Eigen::Vector3f n = (local.pts[t[1]] - local.pts[t[0]]).cross(local.pts[t[2]] - local.pts[t[0]]);
        if (beside[i] >= 0) {
            const Triangle& u = local.faces[static_cast<std::size_t>(beside[i])];
            const Eigen::Vector3f other = (local.pts[u[1]] - local.pts[u[0]]).cross(local.pts[u[2]] - local.pts[u[0]]);
            if (n.dot(other) < minCos * n.norm() * other.norm()) return false;
        }
        if (normals && (n.dot((*normals)[t[0]]) <= 0.f || n.dot((*normals)[t[1]]) <= 0.f)) return false;
        fan.push_back(t);
    }
    local.faces.insert(local.faces.end(), fan.begin(), fan.end());
    return true;
}

// One round: couple and triangulate every loop (steps (2)-(6)); the gaps the rings leave are
// closed afterwards (closeSmall). Returns the number of faces added.
std::size_t fillRound(Local& local, const std::vector<std::vector<std::uint32_t>>& loops, const HolePatchOptions& o) {
    const std::vector<Eigen::Vector3f> surfaceNormal = faceNormals(local);
    const std::vector<Eigen::Vector3f> curveNormal =
        !o.coupling.curve.follow ? std::vector<Eigen::Vector3f>{}
                                 : coherentNormals(local, surfaceNormal, o.coupling.curve.maxFanDegrees);
    std::vector<float> maxEdge(local.pts.size(), 0.f);
    std::vector<std::uint32_t> patchPoints;
    std::vector<float> spacing;
    std::vector<Eigen::Vector3f> frames = surfaceNormal;
    std::vector<std::uint8_t> inPatch(local.pts.size(), 0);
    std::vector<std::uint8_t> flipped;  // new points whose frame faces away from the surroundings
    bool anyNew = false;
    std::size_t newInRound = 0;
    for (const auto& loop : loops) {
        std::vector<Eigen::Vector3f> pos;
        for (std::uint32_t v : loop) pos.push_back(local.pts[v]);
        const FittedPlane plane = fitPlane(pos);
        // The surface's normals along the loop, for the couple curves (zero: not trusted).
        std::vector<Eigen::Vector3f> nrm;
        if (!curveNormal.empty())
            for (std::uint32_t v : loop) nrm.push_back(curveNormal[v]);
        const CouplingResult c = couplePoints(pos, o.coupling, nrm);
        const float l = c.meanEdgeLength;
        borderFrames(local, loop, c.newPoints, l, plane, frames);
        for (std::uint32_t v : loop) {
            if (inPatch[v]) continue;
            inPatch[v] = 1;
            patchPoints.push_back(v);
            spacing.push_back(l);
        }
        if (c.newPoints.empty()) continue;
        anyNew = true;
        newInRound += c.newPoints.size();
        // The side of the surroundings, for the obstacles: the loop's frames are turned like
        // the surface about it, the new points' like the loop's plane.
        Eigen::Vector3f side = Eigen::Vector3f::Zero();
        for (std::uint32_t v : loop) side += frames[v];
        const bool turned = side.dot(plane.normal) < 0;
        // Frames of the new points: the normals of the nearest border vertices, weighted by
        // inverse squared distance.
        const KnnIndex border{std::span<const Eigen::Vector3f>(pos)};
        std::vector<Neighbor> near;
        for (const Eigen::Vector3f& p : c.newPoints) {
            const std::uint32_t id = local.add(p, kNone, true);
            border.knn(p, std::min<std::size_t>(6, pos.size()), near);
            Eigen::Vector3f n = Eigen::Vector3f::Zero();
            for (const Neighbor& nb : near) {
                Eigen::Vector3f nv = frames[loop[nb.index]];
                if (nv.dot(plane.normal) < 0) nv = -nv;
                n += nv / (nb.squaredDistance + 1e-4f * l * l);
            }
            frames.push_back(n.squaredNorm() > 0 ? n.normalized() : plane.normal);
            flipped.resize(frames.size(), 0);
            flipped.back() = turned ? 1 : 0;
            maxEdge.push_back(0.f);
            inPatch.push_back(1);
            patchPoints.push_back(id);
            spacing.push_back(l);
        }
    }
    // No new points in any loop (small holes, and what later rounds leave): the rings and the
    // assembly would only triangulate the border, which the closing does by least area.
    if (!anyNew) return 0;
    // One loop with one new point (a small hole): its star, where it is a fair patch (no face
    // turned over against the surface, none folding by more than 120 degrees), without the
    // rings and the assembly.
    if (loops.size() == 1 && newInRound == 1 &&
        fanTo(local, loops[0], static_cast<std::uint32_t>(local.pts.size() - 1), o.minFaceShape, -0.5f, &surfaceNormal))
        return loops[0].size();
    for (std::size_t i = 0; i < patchPoints.size(); ++i) maxEdge[patchPoints[i]] = 3.f * spacing[i];

    TriangleAssembly assembly(local.pts, frames);
    assembly.addFixedFaces(local.faces);
    // The faces about the hole (and those of earlier rounds) must not be cut: the rings do
    // not see them (patch_obstacles.h).
    float meanSpacing = 0.f;
    for (float s : spacing) meanSpacing += s;
    meanSpacing = spacing.empty() ? 1.f : meanSpacing / static_cast<float>(spacing.size());
    // The frames are unsigned for the assembly; the obstacles need the surroundings' side.
    std::vector<Eigen::Vector3f> up = frames;
    for (std::size_t v = 0; v < flipped.size(); ++v)
        if (flipped[v]) up[v] = -up[v];
    const PatchObstacles obstacles(local.pts, up, local.faces, 2.f * meanSpacing);
    assembly.setObstacleTest(
        [&obstacles](const Triangle& t, bool sectorsChecked) { return obstacles.cuts(t, sectorsChecked); });
    if (patchPoints.size() >= 4) {
        std::vector<Eigen::Vector3f> pts, normals;
        for (std::uint32_t v : patchPoints) {
            pts.push_back(local.pts[v]);
            normals.push_back(frames[v]);
        }
        const KnnIndex index{std::span<const Eigen::Vector3f>(pts)};
        const NeighborTable knn = index.allNeighbors(std::min(o.k, pts.size() - 1));
        LocalDelaunayOptions ld;
        ld.mu = o.mu;
        ld.maxSectorDegrees = o.maxSectorDegrees;
        const LocalRings rings = computeLocalRings(pts, normals, knn, spacing, ld);
        assembly.addPass(rings, patchPoints, maxEdge);
    }
    // Orientation only: the gaps are closed by loop triangulation (closeSmall), not the assembly.
    assembly.closeSmallLoops(0);
    std::vector<Triangle> added = newFaces(local, assembly.takeTriangles(), o.minFaceShape);
    local.faces.insert(local.faces.end(), added.begin(), added.end());
    return added.size();
}

// A gap of three vertices with no area (u, b, w, b on the segment uw, to the tolerance): a
// patch face runs along uw past b, a T-junction, and no face can close it. That face (w, u, y)
// is split at b into (w, b, y) and (b, u, y), which closes the gap; only patch faces (the
// mesh's own stay as they are), and only when both halves are proper faces.
bool splitAcrossFlatGap(Local& local, const std::vector<std::uint32_t>& loop, double minShape) {
    if (loop.size() != 3 || properFace(local.pts, {loop[0], loop[1], loop[2]}, minShape)) return false;
    // The longest edge is the one b lies on.
    std::size_t longest = 0;
    float best = -1.f;
    for (std::size_t i = 0; i < 3; ++i) {
        const float d = (local.pts[loop[(i + 1) % 3]] - local.pts[loop[i]]).squaredNorm();
        if (d > best) best = d, longest = i;
    }
    const std::uint32_t u = loop[longest], w = loop[(longest + 1) % 3], b = loop[(longest + 2) % 3];
    for (std::size_t f = local.collar; f < local.faces.size(); ++f) {
        const Triangle t = local.faces[f];
        for (int k = 0; k < 3; ++k) {
            // The face on edge u-w, in its own direction x -> z, third vertex y.
            const std::uint32_t x = t[k], z = t[(k + 1) % 3], y = t[(k + 2) % 3];
            if (!((x == u && z == w) || (x == w && z == u)) || y == b) continue;
            const Triangle first{x, b, y}, second{b, z, y};
            if (!properFace(local.pts, first, minShape) || !properFace(local.pts, second, minShape)) return false;
            for (const Triangle& g : local.faces) {  // b - y must be no edge yet
                const bool hasB = g[0] == b || g[1] == b || g[2] == b, hasY = g[0] == y || g[1] == y || g[2] == y;
                if (hasB && hasY) return false;
            }
            local.faces[f] = first;
            local.faces.push_back(second);
            return true;
        }
    }
    return false;
}

// A loop no patch without new points closes (its vertices joined by edges elsewhere, so every
// triangulation needs a diagonal that is an edge already): a new point at its centre and a fan
// of faces to it (fanTo), folding back by no more than 165 degrees: a thin blade's margin turns
// the normal by up to that (an edge angle of 15), and a loop round it needs such faces.
bool fanFromCentre(Local& local, const std::vector<std::uint32_t>& loop, double minShape) {
    if (loop.size() < 3) return false;
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    for (std::uint32_t v : loop) centre += local.pts[v];
    centre /= static_cast<float>(loop.size());
    const auto c = local.add(centre, kNone, true);
    if (fanTo(local, loop, c, minShape, -0.966f)) return true;
    local.pts.pop_back(), local.global.pop_back(), local.fillable.pop_back();
    return false;
}

// The loops of at most `upTo` edges closed without new points by loop triangulation
// (mesh/loop_triangulation.h): the minimum-area patch of proper faces, avoiding folds onto the
// faces beside the loop and faces that cut the faces about the hole (patch_obstacles.h) where
// any patch does. Removes the loops it closed from `loops`.
void closeSmallOnce(Local& local, std::vector<std::vector<std::uint32_t>>& loops, std::size_t upTo,
                    const HolePatchOptions& o, std::vector<std::vector<std::uint32_t>>& failed) {
    std::vector<std::vector<std::uint32_t>> small, rest;
    double edges = 0, length = 0;
    for (auto& l : loops) {
        if (l.size() > upTo) {
            rest.push_back(std::move(l));
            continue;
        }
        for (std::size_t i = 0; i < l.size(); ++i) length += (local.pts[l[(i + 1) % l.size()]] - local.pts[l[i]]).norm();
        edges += static_cast<double>(l.size());
        // A loop through a vertex twice as its simple pieces, each closed on its own.
        for (auto& piece : simpleLoops(l))
            if (piece.size() >= 3) small.push_back(std::move(piece));
    }
    loops.clear();
    if (small.empty()) {
        loops = std::move(rest);
        return;
    }
    // The obstacles, built when a patch first needs the test (loop triangulation asks only
    // about the patch it chose): they hold spans, so over a copy of the faces, which the
    // closing appends to.
    std::vector<Triangle> fixed;
    std::vector<Eigen::Vector3f> up;
    std::optional<PatchObstacles> obstacles;
    // The faces about the hole and the patch's so far are the obstacles, and only those near
    // the loops can be cut: whose box meets the loops' box grown by the longest loop edge
    // (PatchObstacles looks half of it farther). Over the mesh's faces alone: 15 intersecting
    // pairs instead of 10 on the bench's punched hand axe, for 8 % fewer instructions.
    Eigen::AlignedBox3f near;
    float longestEdge = 0;
    for (const auto& l : small)
        for (std::size_t i = 0; i < l.size(); ++i) {
            near.extend(local.pts[l[i]]);
            longestEdge = std::max(longestEdge, (local.pts[l[(i + 1) % l.size()]] - local.pts[l[i]]).norm());
        }
    near.min().array() -= longestEdge, near.max().array() += longestEdge;
    auto cuts = [&](const Triangle& t) {
        // A face among new points only lies a sphere radius off the mesh's faces at least: what
        // the closing could fold onto a spike shares the spike's tip or an edge by its side.
        if (local.global[t[0]] == kNone && local.global[t[1]] == kNone && local.global[t[2]] == kNone) return false;
        if (!obstacles) {
            for (const Triangle& f : local.faces) {
                Eigen::AlignedBox3f box(local.pts[f[0]]);
                box.extend(local.pts[f[1]]).extend(local.pts[f[2]]);
                if (box.intersects(near)) fixed.push_back(f);
            }
            up = faceNormals(local);
            obstacles.emplace(local.pts, up, fixed, static_cast<float>(2.0 * length / edges));
        }
        // Faces that share a vertex with t are not tested: the fold test sees those across
        // the loop's edges, and the rest meet t at a loop corner, inside which the patch lies
        // (16 % fewer instructions on the punched knife; the spike test and the bench's
        // intersecting pairs unchanged).
        return obstacles->cuts(t, true);
    };
    LoopTriangulationOptions lo;
    lo.minShape = o.minFaceShape;
    lo.maxEdges = upTo;
    const LoopClosingReport r = closeLoops(local.pts, local.faces, small, cuts, lo);
    for (std::size_t i : r.open)
        if (!splitAcrossFlatGap(local, small[i], o.minFaceShape) && !fanFromCentre(local, small[i], o.minFaceShape)) {
            failed.push_back(small[i]);
            loops.push_back(std::move(small[i]));
        }
    for (auto& l : rest) loops.push_back(std::move(l));
}

// The patch faces on the edges of `loops`; whether there were any.
bool dropPatchFacesBeside(Local& local, const std::vector<std::vector<std::uint32_t>>& loops) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (const auto& l : loops)
        for (std::size_t i = 0; i < l.size(); ++i)
            edges.emplace_back(std::min(l[i], l[(i + 1) % l.size()]), std::max(l[i], l[(i + 1) % l.size()]));
    std::sort(edges.begin(), edges.end());
    std::size_t kept = local.collar;
    for (std::size_t f = local.collar; f < local.faces.size(); ++f) {
        const Triangle& t = local.faces[f];
        bool beside = false;
        for (int k = 0; k < 3 && !beside; ++k)
            beside = std::binary_search(edges.begin(), edges.end(),
                                        std::pair{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])});
        if (!beside) local.faces[kept++] = t;
    }
    const bool dropped = kept < local.faces.size();
    local.faces.resize(kept);
    return dropped;
}

// closeSmallOnce; where a loop stays open, the patch faces beside it go and the larger gap is
// closed instead (twice at most): a gap that only folded faces could close next to a thin
// margin is often one whose neighbours, taken out, leave a loop that closes flat.
void closeSmall(Local& local, std::vector<std::vector<std::uint32_t>>& loops, std::size_t upTo, const HolePatchOptions& o) {
    std::vector<std::vector<std::uint32_t>> failed;
    closeSmallOnce(local, loops, upTo, o, failed);
    for (int grow = 0; grow < 2 && !failed.empty(); ++grow) {
        if (!dropPatchFacesBeside(local, failed)) break;
        loops = innerLoops(local);
        failed.clear();
        closeSmallOnce(local, loops, upTo, o, failed);
    }
}

}  // namespace

HolePatch fillHole(const IndexedMesh& mesh, const VertexFaces& around, const Hole& hole, const HolePatchOptions& o) {
    HolePatch out;
    if (hole.loop.size() < 3) return out;
    // The ring of faces about the border: the context the patch must fit against, and with the
    // patch all that smoothing and fairing read (the neighbours of a new point are new points
    // or border vertices, whose neighbours are the ring's).
    std::vector<std::uint32_t> ring;
    for (std::uint32_t v : hole.loop)
        for (std::uint32_t f : around.of(v)) ring.push_back(f);
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    // Mesh vertices to local ones in the order first seen (border first), by a flat table:
    // no allocation per vertex.
    Local local;
    FlatIndex toLocal(hole.loop.size() + 3 * ring.size());
    auto localOf = [&](std::uint32_t g, bool canFill) {
        const auto [id, fresh] = toLocal.insert(g, static_cast<std::uint32_t>(local.pts.size()));
        if (fresh) local.add(mesh.vertices.position(g), g, canFill);
        return id;
    };
    for (std::uint32_t v : hole.loop) localOf(v, true);
    for (std::uint32_t f : ring) {
        const Triangle& t = mesh.triangles[f];
        local.faces.push_back({localOf(t[0], false), localOf(t[1], false), localOf(t[2], false)});
    }
    if (local.pts.size() >= (1u << 21)) throw InvalidArgument("hole filling: a hole with more than two million points");
    local.collar = local.faces.size();

    // The first round's loop is the hole's own; across a sharp edge, the part of it on one
    // face closed by the crease carried across (hole_crease.h): the part on the other face is
    // then the next round's loop.
    std::vector<std::uint32_t> first;
    for (std::uint32_t v : hole.loop) first.push_back(toLocal.insert(v, 0).first);
    std::vector<std::uint8_t> crease;
    if (o.keepCreases) {
        const std::vector<Eigen::Vector3f> normal = faceNormals(local);
        std::vector<Eigen::Vector3f> pos, nrm;
        for (std::uint32_t v : first) pos.push_back(local.pts[v]), nrm.push_back(normal[v]);
        const CreaseSplit split = findCrease(pos, nrm, static_cast<float>(hole.meanEdgeLength));
        if (split.found) {
            const std::size_t m = first.size();
            std::vector<std::uint32_t> side;  // from `to` over one face to `from`, then the crease back
            for (std::size_t i = split.to;; i = (i + 1) % m) {
                side.push_back(first[i]);
                if (i == split.from) break;
            }
            crease.assign(local.pts.size(), 0);
            for (const Eigen::Vector3f& p : split.points) {
                side.push_back(local.add(p, kNone, true));
                crease.push_back(1);
            }
            first = std::move(side);
            ++out.creases;
        }
    }
    // The loops still open, found once after each change of the faces (not again before the
    // closing round and for leftOpen when nothing changed).
    std::vector<std::vector<std::uint32_t>> loops{first};
    bool current = false;  // loops == innerLoops(local)? (the first round's is the hole's own)
    bool progressed = true;
    for (int round = 0; round < o.maxRounds && progressed && !loops.empty(); ++round) {
        ++out.rounds;
        progressed = fillRound(local, loops, o) > 0;
        if (!progressed) break;
        loops = innerLoops(local), current = true;
        closeSmall(local, loops, o.closeGapsUpTo, o);
        // Fail fast: rounds that close a hole shrink what is left open. When the border still
        // open has grown to several times the hole's own, the patch is breaking up (couples
        // across a loop that bounds no disc: a long winding gap, a loop round a thin margin),
        // and the next rounds would only add points to more and longer loops. Give up now,
        // leave the hole as it was.
        std::size_t openEdges = 0;
        for (const auto& l : loops) openEdges += l.size();
        if (o.maxOpenGrowth > 0 && static_cast<double>(openEdges) > o.maxOpenGrowth * static_cast<double>(hole.loop.size())) {
            HolePatch gaveUp;
            gaveUp.rounds = out.rounds;
            gaveUp.creases = out.creases;
            gaveUp.leftOpen = 1;
            gaveUp.gaveUp = true;
            gaveUp.openEdgesAtGiveUp = openEdges;
            gaveUp.openLoopsAtGiveUp = loops.size();
            return gaveUp;
        }
    }
    if (!current) loops = innerLoops(local);
    if (!loops.empty()) {
        closeSmall(local, loops, o.finalCloseUpTo, o);
    }
    out.leftOpen = loops.size();

    std::vector<std::uint8_t> free(local.pts.size(), 0);
    for (std::size_t v = 0; v < local.pts.size(); ++v)
        free[v] = local.global[v] == kNone && (v >= crease.size() || !crease[v]) ? 1 : 0;
    // One adjacency for both (the faces do not change any more).
    const Adjacency adj = adjacency(local.pts.size(), local.faces);
    laplacianSmooth(local.pts, local.faces, adj, free, o.smoothingIterations);
    if (o.fair) fairBiLaplacian(local.pts, local.faces, adj, free, o.fairScreening);

    // New points that no face took are dropped (they would be isolated vertices).
    std::vector<std::uint8_t> used(local.pts.size(), 0);
    for (std::size_t f = local.collar; f < local.faces.size(); ++f)
        for (std::uint32_t v : local.faces[f]) used[v] = 1;
    std::vector<std::uint32_t> newIndex(local.pts.size(), kNone);
    for (std::size_t v = 0; v < local.pts.size(); ++v)
        if (local.global[v] == kNone && used[v]) {
            newIndex[v] = static_cast<std::uint32_t>(out.newPoints.size()) | kNewVertex;
            out.newPoints.push_back(local.pts[v]);
        }
    for (std::size_t f = local.collar; f < local.faces.size(); ++f) {
        Triangle t = local.faces[f];
        for (auto& v : t) v = local.global[v] != kNone ? local.global[v] : newIndex[v];
        out.faces.push_back(t);
    }
    return out;
}

}  // namespace lithoscan
