#include "reconstruction/triangle_assembly.h"

#include "mesh/orientation.h"
#include "mesh/vertex_parts.h"

#include <algorithm>
#include <iterator>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <unordered_map>

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace lithoscan::recon {
namespace {

constexpr float kTwoPi = 2.f * std::numbers::pi_v<float>;
// Islands (tinyComponents) are fewer faces than this; they, and flaps (dropFlaps), are cut only
// beside a surface of at least kLargeSurfaceFaces.
constexpr std::size_t kIslandFaces = 24;
constexpr std::size_t kLargeSurfaceFaces = 100 * kIslandFaces;


float longestEdge(std::span<const Eigen::Vector3f> p, const Triangle& t) {
    return std::sqrt(std::max({(p[t[0]] - p[t[1]]).squaredNorm(), (p[t[1]] - p[t[2]]).squaredNorm(),
                               (p[t[2]] - p[t[0]]).squaredNorm()}));
}

}  // namespace

Triangle TriangleAssembly::sortedCorners(std::uint32_t a, std::uint32_t b, std::uint32_t c) noexcept {
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    return {a, b, c};
}

TriangleAssembly::TriangleAssembly(std::span<const Eigen::Vector3f> points, std::vector<Eigen::Vector3f> frameNormals)
    : points_(points), frame_(std::move(frameNormals)), vertexFaces_(points.size()) {}

std::size_t TriangleAssembly::edgeFaces(std::uint32_t a, std::uint32_t b) const {
    std::size_t n = 0;
    for (std::uint32_t f : vertexFaces_[a]) {
        const Triangle& t = faces_[f];
        n += (t[0] == b || t[1] == b || t[2] == b) ? 1 : 0;
    }
    return n;
}

namespace {

// A stand-in for atan2 that runs round the circle the same way, on [0, 4) (the "diamond
// angle"): whether arcs overlap depends only on the cyclic order of their ends, which it keeps,
// and it needs no trigonometry (fits() asks it some forty times per candidate).
float pseudoAngle(float y, float x) {
    const float s = std::abs(x) + std::abs(y);
    if (!(s > 0.f)) return 0.f;
    if (y >= 0.f) return x >= 0.f ? y / s : 1.f - x / s;
    return x < 0.f ? 2.f - y / s : 3.f + x / s;
}

}  // namespace

bool TriangleAssembly::sectorFree(std::uint32_t p, std::uint32_t a, std::uint32_t b) const {
    if (vertexFaces_[p].empty()) return true;
    Eigen::Vector3f u, v;
    tangentBasis(frame_[p], u, v);
    const Eigen::Vector3f o = points_[p];
    constexpr float kTurn = 4.f, kHalfTurn = 2.f;  // a full and a half turn in pseudo-angle
    // The arc (start, length) of the corner at p, the shorter way round: counter-clockwise from
    // x to y when y lies to the left of x (cross >= 0), else from y to x.
    auto arc = [&](std::uint32_t x, std::uint32_t y, float& start, float& length) {
        const Eigen::Vector3f dx = points_[x] - o, dy = points_[y] - o;
        const float xu = dx.dot(u), xv = dx.dot(v), yu = dy.dot(u), yv = dy.dot(v);
        const float ax = pseudoAngle(xv, xu), ay = pseudoAngle(yv, yu);
        const bool leftTurn = xu * yv - xv * yu >= 0.f;
        start = leftTurn ? ax : ay;
        length = leftTurn ? ay - ax : ax - ay;
        if (length < 0) length += kTurn;
        if (length > kHalfTurn && xu * yv - xv * yu == 0.f) length = kHalfTurn;  // opposite directions
    };
    float s1, l1;
    arc(a, b, s1, l1);
    constexpr float eps = 1e-5f;
    for (std::uint32_t f : vertexFaces_[p]) {
        const Triangle& t = faces_[f];
        std::uint32_t c = UINT32_MAX, d = UINT32_MAX;
        for (std::uint32_t w : t) {
            if (w == p) continue;
            (c == UINT32_MAX ? c : d) = w;
        }
        float s2, l2;
        arc(c, d, s2, l2);
        float delta = s2 - s1;
        if (delta < 0) delta += kTurn;
        if (delta < l1 - eps || delta > kTurn - l2 + eps) return false;
    }
    return true;
}

bool TriangleAssembly::fits(const Triangle& t, bool checkSectors) const {
    for (int k = 0; k < 3; ++k)
        if (edgeFaces(t[k], t[(k + 1) % 3]) >= 2) return false;
    const Triangle key = sortedCorners(t[0], t[1], t[2]);
    for (std::uint32_t f : vertexFaces_[t[0]])
        if (sortedCorners(faces_[f][0], faces_[f][1], faces_[f][2]) == key) return false;
    if (!checkSectors) return true;
    // The triangle must turn the same way about the frames of all three vertices (frames are
    // unsigned, so compare each pair after aligning them): a sliver whose corners disagree
    // would fold the surface.
    const Eigen::Vector3f nt = (points_[t[1]] - points_[t[0]]).cross(points_[t[2]] - points_[t[0]]);
    for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f& fa = frame_[t[k]];
        const Eigen::Vector3f& fb = frame_[t[(k + 1) % 3]];
        if (nt.dot(fa) * nt.dot(fb) * fa.dot(fb) < 0.f) return false;
    }
    return sectorFree(t[0], t[1], t[2]) && sectorFree(t[1], t[2], t[0]) && sectorFree(t[2], t[0], t[1]);
}

void TriangleAssembly::insert(const Triangle& t) {
    const auto id = static_cast<std::uint32_t>(faces_.size());
    faces_.push_back(t);
    for (std::uint32_t v : t) vertexFaces_.push(v, id);
}

void TriangleAssembly::addPass(const LocalRings& rings, std::span<const std::uint32_t> toGlobal,
                               std::span<const float> maxEdge, std::span<const std::uint8_t> shared) {
    compactFaces();
    const std::size_t n = rings.pointCount();
    auto allShared = [&](const Triangle& t) {
        return !shared.empty() && shared[t[0]] && shared[t[1]] && shared[t[2]];
    };
    // Gopi's agreement, counted where the proposals are: the triangle that p proposes from
    // two consecutive ring neighbours a and b has a vote from a when p and b are consecutive
    // in a's ring, and likewise from b. Of its proposers the one with the lowest index
    // reports it, so each triangle is reported once, and blocks of points are gathered in
    // order: the result does not depend on the thread count.
    auto joins = [&](std::uint32_t q, std::uint32_t x, std::uint32_t y) {
        const auto ring = rings.ring(q);
        const auto open = rings.open(q);
        const std::size_t m = ring.size();
        for (std::size_t j = 0; j < m; ++j) {  // x may stand twice in a ring that is made by hand
            if (ring[j] != x) continue;
            const std::size_t next = (j + 1) % m, prev = (j + m - 1) % m;
            if ((ring[next] == y && !open[j]) || (ring[prev] == y && !open[prev])) return true;
        }
        return false;
    };
    struct Voted {
        Triangle t;
        std::uint8_t votes;
        float longest;
    };
    struct Part {
        std::vector<Triangle> three;
        std::vector<Voted> two, one;
        std::size_t proposed = 0;
    };
    const std::size_t block = 8192;
    const std::size_t blocks = (n + block - 1) / block;
    std::vector<Part> parts(blocks);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
        for (std::size_t blk = r.begin(); blk != r.end(); ++blk) {
            Part& out = parts[blk];
            for (std::uint32_t i = static_cast<std::uint32_t>(blk * block), end = static_cast<std::uint32_t>(std::min(n, (blk + 1) * block)); i < end; ++i) {
                const auto ring = rings.ring(i);
                const auto open = rings.open(i);
                const std::size_t m = ring.size();
                for (std::size_t j = 0; j < m; ++j) {
                    // A ring of two has both sectors on the same pair: it proposes that triangle once.
                    if (open[j] || (m == 2 && j == 1 && !open[0])) continue;
                    ++out.proposed;
                    const std::uint32_t a = ring[j], b = ring[(j + 1) % m];
                    const bool byA = joins(a, i, b), byB = joins(b, i, a);
                    // Reported by its first proposer in the pass's order, which is the points'.
                    if ((byA && a < i) || (byB && b < i)) continue;
                    const Triangle t = sortedCorners(toGlobal[i], toGlobal[a], toGlobal[b]);
                    const int votes = 1 + int(byA) + int(byB);
                    if (votes == 3) out.three.push_back(t);
                    else (votes == 2 ? out.two : out.one).push_back({t, static_cast<std::uint8_t>(votes), longestEdge(points_, t)});
                }
            }
        }
    });

    std::vector<std::uint8_t> touched(vertexFaces_.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertexFaces_.size(), 16384), [&](const auto& r) {
        for (std::size_t v = r.begin(); v != r.end(); ++v) touched[v] = vertexFaces_[v].empty() ? 0 : 1;
    });
    std::vector<Voted> two, one;
    std::size_t threes = 0;
    for (const Part& p : parts) threes += p.three.size();
    faces_.reserve(faces_.size() + threes);
    for (Part& p : parts) {
        counts_.proposed += p.proposed;
        for (const Triangle& t : p.three) {
            if (allShared(t)) {
                ++counts_.rejected;
                continue;
            }
            // Consecutive in all three rings: no two such triangles overlap at a vertex or
            // share an edge with a third, so only vertices that an earlier pass gave faces
            // need the test.
            const bool earlier = touched[t[0]] || touched[t[1]] || touched[t[2]];
            if (!earlier || fits(t)) {
                insert(t);
                ++counts_.byThree;
            } else {
                ++counts_.rejected;
            }
        }
        for (const Voted& v : p.two) {
            if (allShared(v.t)) ++counts_.rejected;
            else two.push_back(v);
        }
        for (const Voted& v : p.one) {
            if (allShared(v.t)) ++counts_.rejected;
            else one.push_back(v);
        }
        std::vector<Triangle>().swap(p.three);
    }
    std::vector<Part>().swap(parts);
    auto byShortest = [](const Voted& a, const Voted& b) {
        return a.longest != b.longest ? a.longest < b.longest : a.t < b.t;
    };
    std::sort(two.begin(), two.end(), byShortest);
    for (const Voted& c : two) {
        if (fits(c.t)) {
            insert(c.t);
            ++counts_.byTwo;
        } else {
            ++counts_.rejected;
        }
    }
    std::sort(one.begin(), one.end(), byShortest);
    for (const Voted& c : one) {
        const float limit = std::min({maxEdge[c.t[0]], maxEdge[c.t[1]], maxEdge[c.t[2]]});
        if (c.longest <= limit && fits(c.t)) {
            insert(c.t);
            ++counts_.byOne;
        } else {
            ++counts_.rejected;
        }
    }
}

std::vector<std::uint32_t> TriangleAssembly::borderVertices() const {
    // Each vertex looks at its own fan: in parallel blocks, joined in order. v is on a border
    // when an edge v-w has one face: w stands in exactly one face of v's fan, so the fan's other
    // corners, sorted, show a value once.
    const std::size_t nv = vertexFaces_.size(), block = 16384;
    std::vector<std::vector<std::uint32_t>> parts((nv + block - 1) / block);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, parts.size(), 1), [&](const auto& r) {
        std::vector<std::uint32_t> corners;
        for (std::size_t b = r.begin(); b != r.end(); ++b)
            for (auto v = static_cast<std::uint32_t>(b * block), end = static_cast<std::uint32_t>(std::min(nv, (b + 1) * block)); v < end; ++v) {
                const auto fan = vertexFaces_[v];
                if (fan.empty()) continue;
                corners.clear();
                for (std::uint32_t f : fan)
                    for (std::uint32_t w : faces_[f])
                        if (w != v) corners.push_back(w);
                std::sort(corners.begin(), corners.end());
                bool border = false;
                for (std::size_t i = 0; i < corners.size() && !border;) {
                    std::size_t j = i + 1;
                    while (j < corners.size() && corners[j] == corners[i]) ++j;
                    border = j - i == 1;
                    i = j;
                }
                if (border) parts[b].push_back(v);
            }
    });
    std::vector<std::uint32_t> out;
    for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
}

std::vector<std::uint32_t> TriangleAssembly::tinyComponents(const std::vector<std::uint32_t>& part,
                                                             std::size_t parts) const {
    // Islands of a few faces beside a large surface: points that one layer or ring took
    // differently from their neighbours, left floating in a gap they would otherwise close.
    // An island is faces joined through vertices; `part` joins them through edges (the
    // orientation's flood), so an island is made of parts. Only parts smaller than an island
    // can be in one: they are joined to every part that shares a vertex with them, and those
    // sets are measured (a set that holds a larger part is no island whatever else it holds).
    std::vector<std::uint32_t> size(parts, 0);
    for (std::uint32_t p : part) ++size[p];
    const std::size_t largest = size.empty() ? 0 : *std::max_element(size.begin(), size.end());
    std::vector<std::uint32_t> out;
    // Islands are cut only beside a large surface; whether the largest set of parts is large
    // enough needs all of them joined, which a surface whose every part is small has to pay for.
    if (largest < kLargeSurfaceFaces) return tinyComponentsByVertices(kIslandFaces);
    std::vector<std::uint32_t> parent(parts);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    };
    bool anySmall = false;
    for (std::uint32_t f = 0; f < faces_.size(); ++f) {
        if (size[part[f]] >= kIslandFaces) continue;
        anySmall = true;
        for (std::uint32_t v : faces_[f])
            for (std::uint32_t g : vertexFaces_[v]) parent[find(part[f])] = find(part[g]);
    }
    if (!anySmall) return out;
    std::vector<std::uint32_t> joined(parts, 0);
    for (std::uint32_t p = 0; p < parts; ++p) joined[find(p)] += size[p];
    for (std::uint32_t f = 0; f < faces_.size(); ++f)
        if (size[part[f]] < kIslandFaces && joined[find(part[f])] < kIslandFaces) out.push_back(f);
    return out;
}

std::vector<std::uint32_t> TriangleAssembly::tinyComponentsByVertices(std::size_t islandFaces) const {
    VertexParts parts(vertexFaces_.size(), faces_);
    std::vector<std::uint32_t> size(vertexFaces_.size(), 0);
    for (const Triangle& t : faces_) ++size[parts.root(t[0])];
    const std::size_t largest = size.empty() ? 0 : *std::max_element(size.begin(), size.end());
    std::vector<std::uint32_t> out;
    if (largest < 100 * islandFaces) return out;
    for (std::uint32_t f = 0; f < faces_.size(); ++f)
        if (size[parts.root(faces_[f][0])] < islandFaces) out.push_back(f);
    return out;
}

std::vector<std::uint32_t> TriangleAssembly::acrossEdges() const {
    // Each vertex answers for the edges that start at it (x -> y, x at corner k of a face in
    // its fan), from its fan's faces read once: every face's edge is answered by exactly one
    // vertex, so the vertices run in parallel.
    std::vector<std::uint32_t> across(3 * faces_.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertexFaces_.size(), 8192), [&](const auto& r) {
        std::vector<Triangle> fanFaces;
        for (std::size_t x = r.begin(); x != r.end(); ++x) {
            const auto& fan = vertexFaces_[x];
            fanFaces.clear();
            for (std::uint32_t f : fan) fanFaces.push_back(faces_[f]);
            for (std::size_t i = 0; i < fan.size(); ++i)
                for (int k = 0; k < 3; ++k) {
                    if (fanFaces[i][k] != x) continue;
                    const std::uint32_t y = fanFaces[i][(k + 1) % 3];
                    std::uint32_t other = kNoFace;
                    for (std::size_t j = 0; j < fan.size(); ++j) {
                        if (j == i) continue;
                        const Triangle& t = fanFaces[j];
                        if (t[0] == y || t[1] == y || t[2] == y) other = other == kNoFace ? fan[j] : kManyFaces;
                    }
                    across[3 * std::size_t{fan[i]} + static_cast<std::size_t>(k)] = other;
                }
        }
    });
    return across;
}

void TriangleAssembly::removeFacesOnBorder(const std::vector<std::uint32_t>& faces,
                                           std::vector<std::pair<std::uint32_t, std::uint32_t>>& border) {
    // The border after: the half-edges of the border before that are still on it (a gap that a
    // patch closed is not; a patch adds no border of its own: its loop edges get their second
    // face and its diagonals two), and the border about the corners of the faces removed, which
    // is all that can have opened.
    std::vector<std::uint32_t> around;
    for (std::uint32_t f : faces)
        if (!isDead(f)) around.insert(around.end(), faces_[f].begin(), faces_[f].end());
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    removeFaces(faces);
    std::erase_if(border, [&](const std::pair<std::uint32_t, std::uint32_t>& e) { return edgeFaces(e.first, e.second) != 1; });
    const auto opened = borderHalfEdgesAround(around);
    border.insert(border.end(), opened.begin(), opened.end());
    std::sort(border.begin(), border.end());
    border.erase(std::unique(border.begin(), border.end()), border.end());
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> TriangleAssembly::borderHalfEdgesAround(
    const std::vector<std::uint32_t>& vertices) const {
    // Only faces at these vertices can have changed their border (faces were removed there, or
    // the border ran there): no need to look at the whole surface again. A face's edge a -> b
    // that no other face shares borders a gap, which runs b -> a.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (std::uint32_t v : vertices)
        for (std::uint32_t f : vertexFaces_[v])
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t x = faces_[f][k], y = faces_[f][(k + 1) % 3];
                if ((x == v || y == v) && edgeFaces(x, y) == 1) out.emplace_back(y, x);
            }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

void TriangleAssembly::removeFaces(const std::vector<std::uint32_t>& faces) {
    counts_.foldedFacesRemoved += faces.size();
    for (std::uint32_t f : faces) {
        if (isDead(f)) continue;
        for (std::uint32_t w : faces_[f]) {
            vertexFaces_.erase(w, f);  // none where the fans dropped it already (mending)
            touched_.push_back(w);
        }
        faces_[f] = {kDeadFace, kDeadFace, kDeadFace};
        ++deadFaces_;
    }
}

void TriangleAssembly::compactFaces() {
    if (deadFaces_ == 0) return;
    // New ids by compaction, in order; every fan renames its faces in place (in parallel:
    // each vertex owns its fan; the dead faces left the fans when they were removed).
    std::vector<std::uint32_t> renamed(faces_.size());
    std::size_t out = 0;
    for (std::size_t f = 0; f < faces_.size(); ++f) {
        if (isDead(static_cast<std::uint32_t>(f))) continue;
        renamed[f] = static_cast<std::uint32_t>(out);
        faces_[out++] = faces_[f];
    }
    faces_.resize(out);
    deadFaces_ = 0;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertexFaces_.size(), 16384), [&](const auto& r) {
        for (std::size_t v = r.begin(); v != r.end(); ++v)
            for (std::uint32_t& f : vertexFaces_.mutableFan(v)) f = renamed[f];
    });
}

std::int64_t TriangleAssembly::faceWith(std::uint32_t a, std::uint32_t b) const {
    for (std::uint32_t f : vertexFaces_[a]) {
        const Triangle& t = faces_[f];
        for (int k = 0; k < 3; ++k)
            if (t[k] == a && t[(k + 1) % 3] == b) return f;
    }
    return -1;
}

std::size_t TriangleAssembly::closeSmallLoops(std::size_t maxEdges, std::size_t seamMaxEdges,
                                              std::span<const std::uint8_t> seam) {
    compactFaces();
    firstFaceOfPass_ = faces_.size();
    touched_.clear();
    // Faces turned over come from the overlap of two layers' borders along their seam; with one
    // pass (and for callers that close the gaps of a mesh of their own) gaps are closed as
    // before, by area and folds alone.
    guardTurnedOver_ = !seam.empty();
    // Orient the faces consistently first: then every gap is bounded by directed half-edges
    // that no face uses, and where two gaps touch at one vertex, walking round that vertex's
    // fan tells which half-edge continues which gap. Two faces that run the same half-edge
    // cannot both be right (the surface folds there): both go, and the gap they leave is
    // closed like any other.
    std::vector<std::uint32_t> part;
    OrientationReport oriented = makeOrientationConsistent(faces_, acrossEdges(), &part, points_);
    std::vector<std::uint32_t> drop = oriented.conflictingFaces;
    const std::vector<std::uint32_t> islands = tinyComponents(part, oriented.components);
    // Flaps (dropFlaps) are faces that nothing joins across an edge: faces alone in their part
    // now, and faces beside the ones the rounds will remove.
    std::vector<std::uint32_t> flapCandidates = facesAlone(part, oriented.components);
    std::vector<std::uint32_t>().swap(part);
    drop.insert(drop.end(), islands.begin(), islands.end());
    std::sort(drop.begin(), drop.end());
    drop.erase(std::unique(drop.begin(), drop.end()), drop.end());
    if (!drop.empty()) {
        removeFacesOnBorder(drop, oriented.borderHalfEdges);  // the rest stays consistent
    }
    if (maxEdges < 3) return 0;  // (no flaps are dropped then, as before)
    // Rounds: a gap that cannot be closed because faces elsewhere already use the edges its
    // patch needs (a knot of faces at the seam of two layers, say) loses those faces, and the
    // larger gap is tried again.
    std::size_t closed = 0;
    constexpr int kRounds = 3;
    bool finalRound = false;
    for (int round = 0; round < kRounds; ++round) {
        blockers_.clear();
        lastRound_ = finalRound || round + 1 == kRounds;
        counts_.loopsTooLong = counts_.loopsNotSimple = counts_.loopsNotFitting = 0;
        overlapping_.clear();
        closed += closeGaps(oriented.borderHalfEdges, maxEdges, seamMaxEdges, seam);
        keepEveryVertexInTheSurface(overlapping_);
        blockers_.insert(blockers_.end(), overlapping_.begin(), overlapping_.end());
        if (blockers_.empty()) {
            // Gaps that only a patch with faces turned over closes, where the faces in the way
            // must stay (they hold a vertex in the surface): the last round closes them as it
            // can, rather than leave them open.
            if (lastRound_ || counts_.loopsNotFitting == 0) break;
            finalRound = true;
            continue;
        }
        std::sort(blockers_.begin(), blockers_.end());
        blockers_.erase(std::unique(blockers_.begin(), blockers_.end()), blockers_.end());
        removeFacesOnBorder(blockers_, oriented.borderHalfEdges);
    }
    if (guardTurnedOver_) counts_.facesTurned = turnOverUpsideDownFaces(seam);
    for (std::uint32_t v : touched_) flapCandidates.insert(flapCandidates.end(), vertexFaces_[v].begin(), vertexFaces_[v].end());
    dropFlaps(std::move(flapCandidates));
    return closed;
}

void TriangleAssembly::dropFlaps(std::vector<std::uint32_t> candidates) {
    // A face with no face across any of its edges, beside a large surface, is a flap: it meets
    // the surface at its corners only (a bow tie there), left by the islands' cut or by faces
    // removed around it since, and its border is a loop of three edges that no patch can close
    // (the patch would lie on it, back to back: hole filling's "holes" of the board's knives).
    if (triangleCount() < kLargeSurfaceFaces) return;
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    std::vector<std::uint32_t> flaps;
    for (std::uint32_t f : candidates) {
        if (isDead(f)) continue;
        const Triangle& t = faces_[f];
        if (faceWith(t[1], t[0]) < 0 && faceWith(t[2], t[1]) < 0 && faceWith(t[0], t[2]) < 0) flaps.push_back(f);
    }
    if (flaps.empty()) return;
    removeFaces(flaps);
    counts_.foldedFacesRemoved -= flaps.size();  // counted on their own
    counts_.flapsRemoved += flaps.size();
}

std::vector<std::uint32_t> TriangleAssembly::facesAlone(const std::vector<std::uint32_t>& part, std::size_t parts) {
    std::vector<std::uint32_t> size(parts, 0);
    for (std::uint32_t p : part) ++size[p];
    std::vector<std::uint32_t> out;
    for (std::uint32_t f = 0; f < part.size(); ++f)
        if (size[part[f]] == 1) out.push_back(f);
    return out;
}

void TriangleAssembly::keepEveryVertexInTheSurface(std::vector<std::uint32_t>& faces) const {
    // Faces that overlap a gap go so that the larger gap can be closed the right way up; but a
    // vertex that would lose all its faces would be left inside the larger gap, out of the
    // surface: its faces stay (its gap is then closed in the last round as it can be).
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    auto listed = [&](std::uint32_t f) { return std::binary_search(faces.begin(), faces.end(), f); };
    std::vector<std::uint32_t> keep;
    for (std::uint32_t f : faces)
        for (std::uint32_t v : faces_[f]) {
            const auto& fan = vertexFaces_[v];
            if (std::all_of(fan.begin(), fan.end(), listed)) keep.insert(keep.end(), fan.begin(), fan.end());
        }
    if (keep.empty()) return;
    std::sort(keep.begin(), keep.end());
    std::vector<std::uint32_t> rest;
    std::set_difference(faces.begin(), faces.end(), keep.begin(), keep.end(), std::back_inserter(rest));
    faces.swap(rest);
}

Eigen::Vector3f TriangleAssembly::faceNormal(const Triangle& t) const {
    return (points_[t[1]] - points_[t[0]]).cross(points_[t[2]] - points_[t[0]]);
}

Eigen::Vector3f TriangleAssembly::cornerNormal(std::uint32_t v, std::uint32_t except) const {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (std::uint32_t f : vertexFaces_[v])
        if (f != except) sum += faceNormal(faces_[f]);
    return sum;
}

bool TriangleAssembly::upsideDown(const Triangle& t, std::uint32_t self) const {
    const Eigen::Vector3f n = faceNormal(t);
    for (std::uint32_t v : t)
        if (n.dot(cornerNormal(v, self)) >= 0.f) return false;
    return true;
}



}  // namespace lithoscan::recon
