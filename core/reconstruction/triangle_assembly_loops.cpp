// The gap closing of TriangleAssembly::closeSmallLoops (seed paper section II, after step 6):
// the gaps that disagreeing rings leave are walked as loops of border half-edges, split where
// they touch themselves, and closed by a minimum-area triangulation (Barequet and Sharir 1995)
// when they are short or narrow. Its rounds and the mending of faces turned over are in
// triangle_assembly.cpp and triangle_assembly_mending.cpp.
#include "reconstruction/triangle_assembly.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace lithoscan::recon {

std::size_t TriangleAssembly::closeGaps(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& gapEdges,
                                        std::size_t maxEdges, std::size_t seamMaxEdges,
                                        std::span<const std::uint8_t> seam) {
    const std::size_t seamLimit = std::max(maxEdges, seam.empty() ? 0 : seamMaxEdges);
    // A walk round a gap is followed to its end, however long: where two layers' borders
    // touch every few vertices along a margin, one walk strings many small gaps together at
    // the vertices they share, and each of those is closed on its own below. A walk longer
    // than all the border edges together is broken.
    const std::size_t longestWalk = gapEdges.size() + 1;
    // The half-edge of the gap that follows p -> q: rotate about q through the faces.
    auto nextGapVertex = [&](std::uint32_t p, std::uint32_t q) -> std::int64_t {
        std::int64_t f = faceWith(q, p);
        if (f < 0) return -1;
        for (std::size_t guard = 0; guard <= vertexFaces_[q].size(); ++guard) {
            const Triangle& t = faces_[f];
            std::uint32_t x = 0;
            for (int k = 0; k < 3; ++k)
                if (t[k] == q) x = t[(k + 2) % 3];  // the face runs q -> p -> x -> q
            const std::int64_t g = faceWith(q, x);
            if (g < 0) return x;
            f = g;
        }
        return -1;
    };
    // gapEdges are sorted: a deterministic order.
    std::unordered_map<std::uint64_t, char> used;
    auto key = [](std::uint32_t a, std::uint32_t b) { return (static_cast<std::uint64_t>(a) << 32) | b; };
    std::size_t closed = 0;
    std::vector<std::uint32_t> loop;
    std::vector<std::vector<std::uint32_t>> pieces;
    for (const auto& [s0, s1] : gapEdges) {
        if (used[key(s0, s1)]) continue;
        loop.assign({s0});
        used[key(s0, s1)] = 1;
        std::uint32_t p = s0, q = s1;
        bool ok = true;
        while (q != s0) {
            if (loop.size() > longestWalk) {
                ok = false;
                break;
            }
            loop.push_back(q);
            const std::int64_t w = nextGapVertex(p, q);
            if (w < 0) {
                ok = false;
                break;
            }
            if (used[key(q, static_cast<std::uint32_t>(w))]) {
                ok = false;  // a gap already walked from another of its edges
                loop.clear();
                break;
            }
            used[key(q, static_cast<std::uint32_t>(w))] = 1;
            p = q;
            q = static_cast<std::uint32_t>(w);
        }
        if (!ok || loop.size() < 3) {
            if (!loop.empty()) ++counts_.loopsNotSimple;
            continue;
        }
        // A gap that touches itself at a vertex (two fans meet there) is split at that vertex
        // into simple loops, each closed on its own if it is small enough.
        pieces.clear();
        splitAtRepeats(loop, pieces);
        for (const auto& piece : pieces) {
            if (piece.size() < 3) continue;
            const bool onSeam =
                !seam.empty() && std::any_of(piece.begin(), piece.end(), [&](std::uint32_t v) { return seam[v] != 0; });
            if (piece.size() > (onSeam ? seamLimit : maxEdges) &&
                (onSeam || piece.size() > narrowMaxEdges_ || !narrow(piece))) {
                ++counts_.loopsTooLong;
                continue;
            }
            if (closeLoop(piece)) ++closed;
        }
    }
    return closed;
}

bool TriangleAssembly::narrow(const std::vector<std::uint32_t>& loop) const {
    // Area over perimeter: half the width of a strip, a quarter of a round hole's diameter. A
    // strip of triangles that the rings did not agree on is about one edge wide (0.5 edge
    // lengths); the voids between random samples that no ring spans measure 0.75 to 1 (a
    // million samples of each tool, 2026-12-21); a round hole of more than 12 edges, and any
    // unscanned region long enough to be let through here, is above 1.
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    double perimeter = 0;
    const Eigen::Vector3d o = points_[loop[0]].cast<double>();
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const Eigen::Vector3d a = points_[loop[i]].cast<double>() - o;
        const Eigen::Vector3d b = points_[loop[(i + 1) % loop.size()]].cast<double>() - o;
        area += 0.5 * a.cross(b);
        perimeter += (b - a).norm();
    }
    const double meanEdge = perimeter / static_cast<double>(loop.size());
    return area.norm() <= kNarrowWidth * meanEdge * perimeter;
}

bool TriangleAssembly::closeLoop(const std::vector<std::uint32_t>& loop) {
    // Minimum-area triangulation of the loop by dynamic programming (Barequet and Sharir
    // 1995): exact for loops this small, and needs no projection, so it also closes
    // loops that wrap around a sharp margin.
    const std::size_t m = loop.size();
    // Diagonals that are edges already would get a third face.
    auto allowed = [&](std::size_t i, std::size_t j) {
        return j == i + 1 || (i == 0 && j == m - 1) || edgeFaces(loop[i], loop[j]) == 0;
    };
    std::vector<double> cost(m * m, 0.0);
    std::vector<std::uint32_t> split(m * m, 0);
    // A patch face on a loop edge must not fold back onto the face on the other side of that
    // edge (min-area alone would allow it on a loop that is not flat).
    auto foldsAt = [&](std::uint32_t a, std::uint32_t b, const Eigen::Vector3f& n) {
        const std::int64_t f = faceWith(b, a);
        if (f < 0) return false;
        const Triangle& t = faces_[f];
        const Eigen::Vector3f other = (points_[t[1]] - points_[t[0]]).cross(points_[t[2]] - points_[t[0]]);
        return n.dot(other) < -0.5f * n.norm() * other.norm();  // more than 120 degrees of turn
    };
    // The surface's own normal at each loop vertex: the sum of its faces' (consistently
    // oriented, area-weighted) normals. A patch face that points away from it at all three of
    // its corners is upside down: the loop's two sides overlap there (where two layers'
    // borders run side by side, one may reach past the other), and min-area alone would fill
    // the overlap with faces turned over. At a sharp margin a corner's normal is the mean of
    // both sides', which a face joining the sides agrees with, so such faces stay allowed.
    cornerNormal_.resize(m);
    for (std::size_t i = 0; i < m; ++i) cornerNormal_[i] = cornerNormal(loop[i], kNoFace);
    // Penalties in the loop's own scale: no triangulation of the loop has more area than
    // `unit` (m - 2 faces, none larger than the squared perimeter), so any patch without a
    // penalty beats one with, and a fold weighs more than every face turned over together.
    double perimeter = 0;
    for (std::size_t i = 0; i < m; ++i) perimeter += (points_[loop[(i + 1) % m]] - points_[loop[i]]).norm();
    const double unit = static_cast<double>(m) * perimeter * perimeter;
    const double foldPenalty = 2.0 * static_cast<double>(m) * unit;
    auto area = [&](std::size_t i, std::size_t j, std::size_t k) {
        const Eigen::Vector3f n = (points_[loop[j]] - points_[loop[i]]).cross(points_[loop[k]] - points_[loop[i]]);
        double a = 0.5 * n.norm();
        const bool fold = (j == i + 1 && foldsAt(loop[i], loop[j], n)) || (k == j + 1 && foldsAt(loop[j], loop[k], n)) ||
                          (i == 0 && k == m - 1 && foldsAt(loop[k], loop[i], n));
        const bool upsideDown = guardTurnedOver_ && n.dot(cornerNormal_[i]) < 0.f && n.dot(cornerNormal_[j]) < 0.f &&
                                n.dot(cornerNormal_[k]) < 0.f;
        if (fold) a += foldPenalty;  // only when nothing else closes the loop
        if (upsideDown) a += unit;   // likewise, and before a fold
        return a;
    };
    for (std::size_t len = 2; len < m; ++len)
        for (std::size_t i = 0; i + len < m; ++i) {
            const std::size_t j = i + len;
            double best = std::numeric_limits<double>::max();
            for (std::size_t k = i + 1; k < j; ++k) {
                if (!allowed(i, k) || !allowed(k, j)) continue;
                const double c = cost[i * m + k] + cost[k * m + j] + area(i, k, j);
                if (c < best) {
                    best = c;
                    split[i * m + j] = static_cast<std::uint32_t>(k);
                }
            }
            cost[i * m + j] = best;
        }
    if (cost[m - 1] == std::numeric_limits<double>::max()) {
        // Every triangulation needs a diagonal that is an edge already: those edges' faces
        // block the gap.
        for (std::size_t i = 0; i < m; ++i)
            for (std::size_t j = i + 2; j < m; ++j) {
                if (i == 0 && j == m - 1) continue;
                for (std::uint32_t f : vertexFaces_[loop[i]]) {
                    const Triangle& t = faces_[f];
                    if (std::find(t.begin(), t.end(), loop[j]) != t.end()) blockers_.push_back(f);
                }
            }
        ++counts_.loopsNotFitting;
        return false;
    }
    std::vector<Triangle> patch;
    std::vector<std::pair<std::size_t, std::size_t>> stack{{0, m - 1}};
    const bool penalized = cost[m - 1] >= unit;
    std::size_t blocking = 0;
    while (!stack.empty()) {
        const auto [i, j] = stack.back();
        stack.pop_back();
        if (j < i + 2) continue;
        const std::size_t k = split[i * m + j];
        patch.push_back({loop[i], loop[k], loop[j]});  // runs the loop's half-edges
        stack.emplace_back(i, k);
        stack.emplace_back(k, j);
        if (penalized && guardTurnedOver_ && !lastRound_) {
            // Only a face turned over (or folded onto a neighbour) closes this loop: the faces
            // on its loop edges are in the way (they overlap the gap); they go, and the larger
            // gap is tried in the next round.
            const Eigen::Vector3f n = (points_[loop[k]] - points_[loop[i]]).cross(points_[loop[j]] - points_[loop[i]]);
            if (area(i, k, j) < 0.5 * n.norm() + 0.5 * unit) continue;
            const std::pair<std::size_t, std::size_t> edges[3] = {{i, k}, {k, j}, {j, i}};
            for (const auto& [a, b] : edges) {
                const bool loopEdge = b == a + 1 || (a == m - 1 && b == 0);
                if (!loopEdge) continue;
                const std::int64_t f = faceWith(loop[b], loop[a]);
                if (f >= 0) {
                    overlapping_.push_back(static_cast<std::uint32_t>(f));
                    ++blocking;
                }
            }
        }
    }
    if (blocking > 0) {
        ++counts_.loopsNotFitting;
        return false;
    }
    // All or nothing: a patch that would break the surface is left open. Sectors are not
    // compared: the patch lies inside a simple loop, and the loop's vertices may carry
    // faces of two layers whose frames disagree.
    std::size_t inserted = 0;
    for (const Triangle& t : patch) {
        if (!fits(t, false)) {
            // An existing face on the same three vertices (a folded pair) blocks it.
            const Triangle key = sortedCorners(t[0], t[1], t[2]);
            for (std::uint32_t f : vertexFaces_[t[0]])
                if (sortedCorners(faces_[f][0], faces_[f][1], faces_[f][2]) == key) blockers_.push_back(f);
            break;
        }
        insert(t);
        ++inserted;
    }
    if (inserted != patch.size()) {
        for (std::size_t i = 0; i < inserted; ++i) {
            const Triangle t = faces_.back();
            for (std::uint32_t w : t) vertexFaces_.pop(w);
            faces_.pop_back();
        }
        ++counts_.loopsNotFitting;
        return false;
    }
    ++counts_.loopsClosed;
    return true;
}

void TriangleAssembly::splitAtRepeats(const std::vector<std::uint32_t>& walk,
                                      std::vector<std::vector<std::uint32_t>>& pieces) {
    // Cut out the innermost repeat first: a stack of the walk so far, and a piece each time a
    // vertex comes round again (where each vertex stands in the stack, so that a long walk
    // costs no more than its length).
    std::vector<std::uint32_t> stack;
    std::unordered_map<std::uint32_t, std::size_t> at;
    for (std::uint32_t v : walk) {
        const auto it = at.find(v);
        if (it != at.end()) {
            const std::size_t from = it->second;
            pieces.emplace_back(stack.begin() + static_cast<std::ptrdiff_t>(from), stack.end());
            for (std::size_t i = from + 1; i < stack.size(); ++i) at.erase(stack[i]);
            stack.resize(from + 1);
        } else {
            at.emplace(v, stack.size());
            stack.push_back(v);
        }
    }
    pieces.push_back(std::move(stack));
}

}  // namespace lithoscan::recon
