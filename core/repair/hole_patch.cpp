#include "repair/hole_patch.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>
#include <functional>

#include <Eigen/Geometry>

#include "base/error.h"
#include "mesh/loop_triangulation.h"
#include "repair/hole_crease.h"
#include "repair/patch_insertion.h"
#include "repair/patch_obstacles.h"
#include "repair/smoothing.h"

namespace lithoscan::repair {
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
                    const HolePatchOptions& o, std::vector<std::vector<std::uint32_t>>& failed,
                    const std::function<bool(const Triangle&)>& admissible, bool strict = false) {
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
        // Faces that share a vertex with t are not tested (unless `strict`): the fold test
        // sees those across the loop's edges, and the rest meet t at a loop corner, inside
        // which the patch lies (16 % fewer instructions on the punched knife; the spike test
        // and the bench's intersecting pairs unchanged).
        return obstacles->cuts(t, !strict);
    };
    LoopTriangulationOptions lo;
    lo.minShape = o.minFaceShape;
    lo.maxEdges = upTo;
    lo.admissible = admissible;
    // A closing held to the loop's plane (admissible) lies inside the loop there, clear of
    // the surroundings that lie flat beside it; those that do not are tested after it
    // (closingCuts), so it needs no obstacle test of its own.
    const LoopClosingReport r =
        admissible ? closeLoops(local.pts, local.faces, small, {}, lo) : closeLoops(local.pts, local.faces, small, cuts, lo);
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
// Returns whether patch faces were taken out (the patch's faces before the call then moved).
// `admissible` as LoopTriangulationOptions' (for the first closing only).
bool closeSmall(Local& local, std::vector<std::vector<std::uint32_t>>& loops, std::size_t upTo, const HolePatchOptions& o,
                const std::function<bool(const Triangle&)>& admissible = {}) {
    std::vector<std::vector<std::uint32_t>> failed;
    closeSmallOnce(local, loops, upTo, o, failed, admissible);
    bool dropped = false;
    for (int grow = 0; grow < 2 && !failed.empty(); ++grow) {
        if (!dropPatchFacesBeside(local, failed)) break;
        dropped = true;
        loops = innerLoops(local);
        failed.clear();
        closeSmallOnce(local, loops, upTo, o, failed, {});
    }
    return dropped;
}

// Whether segments pq and rs cross properly (in the plane).
bool crosses(const Eigen::Vector2f& p, const Eigen::Vector2f& q, const Eigen::Vector2f& r, const Eigen::Vector2f& s) {
    auto side = [](const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c) {
        const float x = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
        return (x > 0) - (x < 0);
    };
    return side(p, q, r) * side(p, q, s) < 0 && side(r, s, p) * side(r, s, q) < 0;
}

// A loop longer than `maxPiece` cut by chords into pieces of at most that many edges, for the
// minimum-area closing, whose cost grows with the cube of the loop's length (a 400-edge loop:
// 10 million sub-chains). Each chord is the shortest between two vertices at least a quarter
// of the loop apart that is no edge yet and, projected onto the loop's plane, crosses no loop
// edge and has its middle inside the loop (so on a non-convex hole it does not leave the hole).
// The closing's faces are only the start: the new points go in and flips follow, so the chord
// need not be an edge of the final patch. A loop with no such chord stays whole.
std::vector<std::vector<std::uint32_t>> cutByChords(const Local& local, const std::vector<std::uint32_t>& loop,
                                                    const FittedPlane& plane, std::size_t maxPiece) {
    std::vector<std::vector<std::uint32_t>> pieces, work{loop};
    if (loop.size() <= maxPiece) return work;
    // Edges among the loop's vertices (a chord must not be one).
    std::vector<std::uint8_t> onLoop(local.pts.size(), 0);
    for (std::uint32_t v : loop) onLoop[v] = 1;
    std::vector<std::uint64_t> edges;
    for (const Triangle& t : local.faces)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = t[k], b = t[(k + 1) % 3];
            if (onLoop[a] && onLoop[b]) edges.push_back((std::uint64_t{std::min(a, b)} << 32) | std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    auto isEdge = [&](std::uint32_t a, std::uint32_t b) {
        return std::binary_search(edges.begin(), edges.end(), (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b));
    };
    while (!work.empty()) {
        std::vector<std::uint32_t> l = std::move(work.back());
        work.pop_back();
        const std::size_t m = l.size();
        if (m <= maxPiece) {
            pieces.push_back(std::move(l));
            continue;
        }
        std::vector<Eigen::Vector3f> pos;
        for (std::uint32_t v : l) pos.push_back(local.pts[v]);
        std::vector<Eigen::Vector2f> q;
        for (const Eigen::Vector3f& p : pos) q.push_back(plane.project(p));
        std::vector<std::pair<float, std::pair<std::uint32_t, std::uint32_t>>> candidates;
        for (std::size_t i = 0; i < m; ++i)
            for (std::size_t d = m / 4; d <= m / 2; ++d) {
                const std::size_t j = (i + d) % m;
                if (l[i] != l[j]) candidates.push_back({(pos[i] - pos[j]).squaredNorm(), {std::uint32_t(i), std::uint32_t(j)}});
            }
        // Only the shortest few are ever tried.
        const std::size_t tried = std::min<std::size_t>(candidates.size(), 256);
        std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(tried), candidates.end());
        auto inside = [&](const Eigen::Vector2f& p) {  // even-odd
            bool in = false;
            for (std::size_t e = 0; e < m; ++e) {
                const Eigen::Vector2f& a = q[e];
                const Eigen::Vector2f& b = q[(e + 1) % m];
                if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x()))
                    in = !in;
            }
            return in;
        };
        bool cut = false;
        for (std::size_t c = 0; c < tried && !cut; ++c) {
            const auto [i, j] = candidates[c].second;
            if (isEdge(l[i], l[j]) || !inside(0.5f * (q[i] + q[j]))) continue;
            bool clear = true;
            for (std::size_t e = 0; e < m && clear; ++e) {
                const std::size_t f = (e + 1) % m;
                if (e == i || e == j || f == i || f == j) continue;
                clear = !crosses(q[i], q[j], q[e], q[f]);
            }
            if (!clear) continue;
            std::vector<std::uint32_t> first, second;
            for (std::size_t k = i;; k = (k + 1) % m) {
                first.push_back(l[k]);
                if (k == j) break;
            }
            for (std::size_t k = j;; k = (k + 1) % m) {
                second.push_back(l[k]);
                if (k == i) break;
            }
            work.push_back(std::move(first));
            work.push_back(std::move(second));
            cut = true;
        }
        if (!cut) pieces.push_back(std::move(l));
    }
    return pieces;
}

// The half-edges (a << 32 | b) of the faces that run between two vertices of `loop`, sorted.
std::vector<std::uint64_t> halfEdgesAmong(const Local& local, const std::vector<std::uint32_t>& loop) {
    std::vector<std::uint8_t> onLoop(local.pts.size(), 0);
    for (std::uint32_t v : loop) onLoop[v] = 1;
    std::vector<std::uint64_t> half;
    for (const Triangle& t : local.faces)
        for (int k = 0; k < 3; ++k)
            if (onLoop[t[k]] && onLoop[t[(k + 1) % 3]]) half.push_back((std::uint64_t{t[k]} << 32) | t[(k + 1) % 3]);
    std::sort(half.begin(), half.end());
    return half;
}

// Whether every edge of `loop` still has a face on one side only (an earlier loop's closing
// can have closed this one too, where it took out patch faces and closed the larger gap).
bool stillOpen(const Local& local, const std::vector<std::uint32_t>& loop) {
    const std::vector<std::uint64_t> half = halfEdgesAmong(local, loop);
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const std::uint32_t a = loop[i], b = loop[(i + 1) % loop.size()];
        const bool ab = std::binary_search(half.begin(), half.end(), (std::uint64_t{a} << 32) | b);
        const bool ba = std::binary_search(half.begin(), half.end(), (std::uint64_t{b} << 32) | a);
        if (ab == ba) return false;
    }
    return true;
}

// The faces before `region` (the mesh's about the hole, earlier rounds') that a patch face
// could pass under: those not facing the patch plane's way within 60 degrees (steep or
// folded in it: a ragged border of a coarse mesh, the other side of a thin blade) and those
// at a border vertex whose fan spans less than 90 degrees (a spike into the hole). Elsewhere
// the surroundings lie flat beside the patch in the plane and a patch face cannot reach
// under them; testing only these keeps the obstacle test off most holes.
std::vector<Triangle> suspectFaces(const Local& local, std::size_t region, const Eigen::Vector3f& up) {
    std::vector<float> fan(local.pts.size(), 0.f);
    for (std::size_t f = 0; f < region; ++f) {
        const Triangle& t = local.faces[f];
        for (int k = 0; k < 3; ++k) {
            if (!local.fillable[t[k]]) continue;  // only border vertices can be a spike's tip
            const Eigen::Vector3f a = local.pts[t[(k + 1) % 3]] - local.pts[t[k]], b = local.pts[t[(k + 2) % 3]] - local.pts[t[k]];
            fan[t[k]] += std::atan2(a.cross(b).norm(), a.dot(b));
        }
    }
    std::vector<Triangle> out;
    for (std::size_t f = 0; f < region; ++f) {
        const Triangle& t = local.faces[f];
        const Eigen::Vector3f n = (local.pts[t[1]] - local.pts[t[0]]).cross(local.pts[t[2]] - local.pts[t[0]]);
        bool suspect = !(n.dot(up) > 0.5f * n.norm());
        for (int k = 0; k < 3 && !suspect; ++k) suspect = local.fillable[t[k]] && fan[t[k]] < 1.5708f;
        if (suspect) out.push_back(t);
    }
    return out;
}

// Whether a face of the closing (from `region` on) with a vertex of the mesh cuts one of the
// faces before it (the mesh's about the hole, earlier rounds'), those that share a vertex
// with it included (patch_obstacles.h).
bool closingCuts(const Local& local, std::size_t region, float l, const std::vector<Triangle>& fixed) {
    if (fixed.empty()) return false;
    const std::vector<Eigen::Vector3f> up = faceNormals(local);
    const PatchObstacles obstacles(local.pts, up, fixed, 2.f * l);
    for (std::size_t f = region; f < local.faces.size(); ++f) {
        const Triangle& t = local.faces[f];
        if (local.global[t[0]] == kNone && local.global[t[1]] == kNone && local.global[t[2]] == kNone) continue;
        if (obstacles.cuts(t, false)) return true;
    }
    return false;
}

// The patch's faces (from `region` on) with a vertex of the mesh that cut a face before them,
// and the patch faces across their edges, taken out, and the gaps closed again by loop
// triangulation with every obstacle tested (strict): the splits and flips compare faces only
// with their neighbours, and a spike of the border (a face of the mesh reaching into the
// hole between two border vertices) can end under a patch face that spans it.
void replaceFacesThatCut(Local& local, std::size_t region, float l, const std::vector<Triangle>& fixed,
                         const HolePatchOptions& o) {
    if (fixed.empty()) return;
    std::vector<std::uint8_t> out(local.faces.size(), 0);
    {
        const std::vector<Eigen::Vector3f> up = faceNormals(local);
        const PatchObstacles obstacles(local.pts, up, fixed, 2.f * l);
        bool any = false;
        for (std::size_t f = region; f < local.faces.size(); ++f) {
            const Triangle& t = local.faces[f];
            if (local.global[t[0]] == kNone && local.global[t[1]] == kNone && local.global[t[2]] == kNone) continue;
            if (obstacles.cuts(t, false)) out[f] = 1, any = true;
        }
        if (!any) return;
    }
    // The faces across their edges too: the gap then has room for faces to the spike's tip.
    std::vector<std::uint64_t> edges;
    std::vector<std::uint8_t> touched(local.pts.size(), 0);
    for (std::size_t f = region; f < local.faces.size(); ++f)
        if (out[f])
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t a = local.faces[f][k], b = local.faces[f][(k + 1) % 3];
                edges.push_back((std::uint64_t{std::min(a, b)} << 32) | std::max(a, b));
            }
    std::sort(edges.begin(), edges.end());
    for (std::size_t f = region; f < local.faces.size(); ++f)
        for (int k = 0; k < 3 && !out[f]; ++k) {
            const std::uint32_t a = local.faces[f][k], b = local.faces[f][(k + 1) % 3];
            if (std::binary_search(edges.begin(), edges.end(), (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b))) out[f] = 2;
        }
    std::size_t kept = region;
    for (std::size_t f = region; f < local.faces.size(); ++f) {
        if (out[f])
            for (std::uint32_t v : local.faces[f]) touched[v] = 1;
        else
            local.faces[kept++] = local.faces[f];
    }
    local.faces.resize(kept);
    std::vector<std::vector<std::uint32_t>> gaps;
    for (auto& loop : innerLoops(local))
        if (std::any_of(loop.begin(), loop.end(), [&](std::uint32_t v) { return touched[v] != 0; })) gaps.push_back(std::move(loop));
    std::vector<std::vector<std::uint32_t>> failed;
    closeSmallOnce(local, gaps, o.finalCloseUpTo, o, failed, {}, true);
    if (!gaps.empty()) closeSmall(local, gaps, o.finalCloseUpTo, o);
}

// Whether the faces from `region` on all turn counter-clockwise in `uv`.
bool turnsAllOneWay(const Local& local, const std::vector<Eigen::Vector2f>& uv, std::size_t region) {
    for (std::size_t f = region; f < local.faces.size(); ++f) {
        const Triangle& t = local.faces[f];
        const Eigen::Vector2f a = uv[t[0]], b = uv[t[1]], c = uv[t[2]];
        if (!((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x() > 0)) return false;
    }
    return true;
}

// The plane a hole's patch is a height field over: through the loop's centre, normal to the
// mean of the surface's normals along it (zero where not known, as at a crease's points). On
// a curved part (a hole over a pot's rounded break) the least-squares plane of the border can
// stand on its edge, and the patch folds in it; the normals' mean does not.
FittedPlane patchPlane(const std::vector<Eigen::Vector3f>& pos, const std::vector<Eigen::Vector3f>& normals) {
    FittedPlane plane = fitPlane(pos);
    Eigen::Vector3f n = Eigen::Vector3f::Zero();
    for (const Eigen::Vector3f& x : normals) n += x;
    if (n.squaredNorm() == 0) return plane;
    n.normalize();
    plane.normal = n;
    plane.u = (std::abs(n.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY()).cross(n).normalized();
    plane.v = n.cross(plane.u);
    return plane;
}

// Twice the signed area of a loop in the plane, and whether it is simple there (no two
// edges cross: then every loop triangulation of faces that all turn its way is a plane one).
std::pair<double, bool> planeLoop(const std::vector<Eigen::Vector2f>& q) {
    const std::size_t m = q.size();
    double area = 0;
    for (std::size_t i = 0; i < m; ++i) {
        const Eigen::Vector2f& a = q[i];
        const Eigen::Vector2f& b = q[(i + 1) % m];
        area += static_cast<double>(a.x()) * b.y() - static_cast<double>(b.x()) * a.y();
    }
    for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = i + 2; j < m; ++j) {
            if (i == 0 && j == m - 1) continue;
            if (crosses(q[i], q[(i + 1) % m], q[j], q[(j + 1) % m])) return {area, false};
        }
    return {area, true};
}

// The loop turned to run against the faces beside it (as closeLoops turns it), so that its
// patch's faces run its way.
std::vector<std::uint32_t> againstTheFaces(const Local& local, std::vector<std::uint32_t> loop) {
    const std::vector<std::uint64_t> half = halfEdgesAmong(local, loop);
    std::size_t forward = 0, backward = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const std::uint32_t a = loop[i], b = loop[(i + 1) % loop.size()];
        forward += std::binary_search(half.begin(), half.end(), (std::uint64_t{b} << 32) | a) ? 1 : 0;
        backward += std::binary_search(half.begin(), half.end(), (std::uint64_t{a} << 32) | b) ? 1 : 0;
    }
    if (backward > forward) std::reverse(loop.begin(), loop.end());
    return loop;
}

// One round (steps (2)-(6)): each loop coupled, its border closed by loop triangulation (cut by
// chords first when long), and its new points put into that closing by splits and Delaunay
// flips restricted to it (patch_insertion.h). Returns whether any loop was closed. What is
// still open afterwards (a loop no patch of proper faces closes; across a sharp edge the
// crease's other side) is the next round's.
bool fillRound(Local& local, const std::vector<std::vector<std::uint32_t>>& loops, const HolePatchOptions& o) {
    const std::vector<Eigen::Vector3f> surfaceNormal = faceNormals(local);
    const std::vector<Eigen::Vector3f> curveNormal =
        !o.coupling.curve.follow ? std::vector<Eigen::Vector3f>{}
                                 : coherentNormals(local, surfaceNormal, o.coupling.curve.maxFanDegrees);
    PatchInsertionOptions po;
    po.minShape = o.minFaceShape;
    bool progressed = false;
    for (std::size_t li = 0; li < loops.size(); ++li) {
        const std::vector<std::uint32_t>& loop = loops[li];
        if (li > 0 && !stillOpen(local, loop)) continue;
        std::vector<Eigen::Vector3f> pos;
        for (std::uint32_t v : loop) pos.push_back(local.pts[v]);
        // The surface's normals along the loop, for the couple curves (zero: not trusted).
        std::vector<Eigen::Vector3f> nrm;
        if (!curveNormal.empty())
            for (std::uint32_t v : loop) nrm.push_back(curveNormal[v]);
        const CouplingResult c = couplePoints(pos, o.coupling, nrm);
        std::vector<std::uint32_t> ids;
        for (const Eigen::Vector3f& p : c.newPoints) ids.push_back(local.add(p, kNone, true));
        // One new point (a small hole): its star, where that is a fair patch (no face turned
        // over against the surface, none folding by more than 120 degrees).
        if (ids.size() == 1 && fanTo(local, loop, ids[0], o.minFaceShape, -0.5f, &surfaceNormal)) {
            progressed = true;
            continue;
        }
        // The closing in the plane of the surface's mean normal when the loop is simple there:
        // only faces that turn the loop's way, so the patch is a plane triangulation and the
        // points go in without folds. Else in space.
        if (ids.empty() && loop.size() == 3) {
            // A loop of three has one patch, its own triangle: nothing for a plane to choose.
            std::vector<std::vector<std::uint32_t>> single{loop};
            const std::size_t faces = local.faces.size();
            const bool dropped = closeSmall(local, single, o.finalCloseUpTo, o);
            progressed = progressed || dropped || single.empty() || local.faces.size() > faces;
            continue;
        }
        const std::vector<std::uint32_t> oriented = againstTheFaces(local, loop);
        std::vector<Eigen::Vector3f> opos, onrm;
        // (The mesh's normals only: a crease's points have the other side's patch about them.)
        for (std::uint32_t v : oriented)
            opos.push_back(local.pts[v]), onrm.push_back(local.global[v] != kNone ? surfaceNormal[v] : Eigen::Vector3f::Zero());
        const FittedPlane plane = patchPlane(opos, onrm);
        std::vector<Eigen::Vector2f> q;
        for (const Eigen::Vector3f& x : opos) q.push_back(plane.project(x));
        const auto [area, simple] = planeLoop(q);
        std::vector<Eigen::Vector2f> uv(local.pts.size());
        for (std::size_t v = 0; v < uv.size(); ++v) uv[v] = plane.project(local.pts[v]);
        if (area < 0)
            for (auto& x : uv) x.y() = -x.y();
        std::function<bool(const Triangle&)> turnsItsWay;
        if (simple && area != 0)
            turnsItsWay = [&uv](const Triangle& t) {
                const Eigen::Vector2f e1 = uv[t[1]] - uv[t[0]], e2 = uv[t[2]] - uv[t[0]];
                return e1.x() * e2.y() - e1.y() * e2.x() > 0;
            };
        const std::size_t before = local.faces.size(), pointsBefore = local.pts.size();
        const std::vector<Triangle> facesBefore = turnsItsWay ? local.faces : std::vector<Triangle>{};
        std::vector<std::vector<std::uint32_t>> pieces = cutByChords(local, oriented, plane, o.closePieceUpTo);
        bool dropped = closeSmall(local, pieces, o.finalCloseUpTo, o, turnsItsWay);
        bool inPlane = static_cast<bool>(turnsItsWay);
        // The faces a patch face could pass under (the same for the closing and the points).
        const std::vector<Triangle> suspects = suspectFaces(local, std::min(before, local.faces.size()), plane.normal);
        if (inPlane && closingCuts(local, before, c.meanEdgeLength, suspects)) {
            // Where the surroundings fold in the plane (a ragged border on a coarse mesh, a
            // spike), a face that turns the loop's way there can pass under them: closed
            // again in space, as a loop without new points is.
            local.faces = facesBefore;
            local.pts.resize(pointsBefore), local.global.resize(pointsBefore), local.fillable.resize(pointsBefore);
            uv.resize(pointsBefore);
            pieces = cutByChords(local, oriented, plane, o.closePieceUpTo);
            dropped = closeSmall(local, pieces, o.finalCloseUpTo, o);
            inPlane = false;
        }
        if (!pieces.empty() && !dropped) {
            // Not closed: the pieces closed so far stay (the rest is a smaller loop of the next
            // round), and the new points are put in the next round, coupled again.
            progressed = progressed || local.faces.size() > before;
            continue;
        }
        progressed = true;
        if (ids.empty() || !pieces.empty()) continue;
        const std::size_t region = dropped ? local.collar : before;
        for (std::size_t v = uv.size(); v < local.pts.size(); ++v) {  // a fan's centre (fanFromCentre)
            uv.push_back(plane.project(local.pts[v]));
            if (area < 0) uv.back().y() = -uv.back().y();
        }
        const bool planar = inPlane && turnsAllOneWay(local, uv, region);
        po.minBorderGap = 0.25 * c.meanEdgeLength;
        po.inPlane = planar;
        po.cell = c.meanEdgeLength;
        po.flipFirst = true;
        insertIntoPatch(local.pts, uv, local.faces, region, ids, po);
        // Faces left between border vertices only that span more than 1.5 l (the closing's,
        // where the sphere rule kept the new points off a stretch of the border): their
        // centre goes in as one more new point, which smoothing and fairing then move onto the
        // surface, where the face would stay a flat chord across it.
        std::vector<std::uint32_t> extra;
        const float reach = 1.5f * c.meanEdgeLength;
        for (std::size_t f = region; f < local.faces.size(); ++f) {
            const Triangle& t = local.faces[f];
            if (local.global[t[0]] == kNone || local.global[t[1]] == kNone || local.global[t[2]] == kNone) continue;
            float longest = 0;
            for (int k = 0; k < 3; ++k) longest = std::max(longest, (local.pts[t[k]] - local.pts[t[(k + 1) % 3]]).norm());
            if (longest <= reach) continue;
            const Eigen::Vector3f centre = (local.pts[t[0]] + local.pts[t[1]] + local.pts[t[2]]) / 3.f;
            const Eigen::Vector2f at = (uv[t[0]] + uv[t[1]] + uv[t[2]]) / 3.f;
            extra.push_back(local.add(centre, kNone, true));
            uv.push_back(at);
        }
        if (!extra.empty()) {
            po.flipFirst = false;  // Delaunay already, from the points' own insertion
            insertIntoPatch(local.pts, uv, local.faces, region, extra, po);
        }
        replaceFacesThatCut(local, region, c.meanEdgeLength, suspects, o);
    }
    return progressed;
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
        progressed = fillRound(local, loops, o);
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
    // One adjacency for both (the faces do not change any more); none when no point is free
    // (most punched holes: closed without new points).
    const bool anyFree = std::find(free.begin(), free.end(), std::uint8_t{1}) != free.end();
    const Adjacency adj = anyFree ? adjacency(local.pts.size(), local.faces) : Adjacency{};
    if (anyFree) laplacianSmooth(local.pts, local.faces, adj, free, o.smoothingIterations);
    if (o.fair && anyFree) {
        // Next to a crease carried across, the new points stay where smoothing put them: the
        // bi-Laplacian reaches over the fixed crease to the other side's points and rounds the
        // sharp edge off (the ball across the knife's edge: 0.052 mm faired, 0.008 smoothed).
        std::vector<std::uint8_t> fairFree = free;
        if (!crease.empty())
            for (const Triangle& t : local.faces)
                for (int k = 0; k < 3; ++k)
                    if (t[k] < crease.size() && crease[t[k]]) fairFree[t[(k + 1) % 3]] = fairFree[t[(k + 2) % 3]] = 0;
        fairBiLaplacian(local.pts, local.faces, adj, fairFree, o.fairScreening);
    }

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

}  // namespace lithoscan::repair
