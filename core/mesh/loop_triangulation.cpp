#include "mesh/loop_triangulation.h"

#include <algorithm>
#include <limits>
#include <unordered_map>
#include <utility>

#include <Eigen/Geometry>

#include "mesh/half_edge_table.h"

namespace lithoscan {
namespace {

constexpr double kInfinite = std::numeric_limits<double>::infinity();

std::uint64_t key(std::uint32_t a, std::uint32_t b) { return halfEdgeKey(a, b); }

// Twice the area and the longest edge squared, in double.
std::pair<double, double> shape(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                                Eigen::Vector3d* normal = nullptr) {
    const Eigen::Vector3d p = a.cast<double>(), q = b.cast<double>(), r = c.cast<double>();
    const Eigen::Vector3d n = (q - p).cross(r - p);
    if (normal) *normal = n;
    const double longest = std::max({(q - p).squaredNorm(), (r - q).squaredNorm(), (p - r).squaredNorm()});
    return {n.norm(), longest};
}

}  // namespace

std::vector<std::vector<std::uint32_t>> simpleLoops(std::span<const std::uint32_t> walk) {
    {  // Most loops visit every vertex once: no map.
        std::vector<std::uint32_t> sorted(walk.begin(), walk.end());
        std::sort(sorted.begin(), sorted.end());
        if (std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end())
            return {std::vector<std::uint32_t>(walk.begin(), walk.end())};
    }
    // The innermost repeat cut out first, from a stack of the walk so far.
    std::vector<std::vector<std::uint32_t>> pieces;
    std::vector<std::uint32_t> stack;
    std::unordered_map<std::uint32_t, std::size_t> at;
    for (std::uint32_t v : walk) {
        const auto it = at.find(v);
        if (it == at.end()) {
            at.emplace(v, stack.size());
            stack.push_back(v);
            continue;
        }
        const std::size_t from = it->second;
        pieces.emplace_back(stack.begin() + static_cast<std::ptrdiff_t>(from), stack.end());
        for (std::size_t i = from + 1; i < stack.size(); ++i) at.erase(stack[i]);
        stack.resize(from + 1);
    }
    pieces.push_back(std::move(stack));
    return pieces;
}

bool properFace(std::span<const Eigen::Vector3f> points, const Triangle& t, double minShape) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return false;
    const auto [twiceArea, longest] = shape(points[t[0]], points[t[1]], points[t[2]]);
    return longest > 0 && twiceArea >= minShape * longest;
}

LoopPatch triangulateLoop(std::span<const Eigen::Vector3f> points, std::span<const std::uint32_t> loop,
                          const LoopEdgeTest& isEdge, const LoopNeighbourNormal& neighbour, const LoopObstacleTest& cuts,
                          const LoopTriangulationOptions& o) {
    LoopPatch out;
    const std::size_t m = loop.size();
    if (m < 3) return out;
    // Diagonals that are edges already would get a third face; a diagonal from a vertex to
    // itself (a loop through a vertex twice) is no edge at all.
    std::vector<std::uint8_t> allowed(m * m, 0);
    for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = i + 1; j < m; ++j) {
            const bool side = j == i + 1 || (i == 0 && j == m - 1);
            allowed[i * m + j] = side || (loop[i] != loop[j] && !(isEdge && isEdge(loop[i], loop[j])));
        }
    // The face across each loop edge i -> i + 1, for the fold test.
    std::vector<Eigen::Vector3d> across(m, Eigen::Vector3d::Zero());
    if (neighbour)
        for (std::size_t i = 0; i < m; ++i) across[i] = neighbour(loop[i], loop[(i + 1) % m]).cast<double>();
    // Penalties in the loop's own scale: no triangulation has more area than `unit` (m - 2
    // faces, none larger than the squared perimeter), so any patch without a penalty beats
    // one with.
    double perimeter = 0;
    for (std::size_t i = 0; i < m; ++i) perimeter += (points[loop[(i + 1) % m]] - points[loop[i]]).cast<double>().norm();
    const double unit = static_cast<double>(m) * perimeter * perimeter;
    const double penalty = 2.0 * static_cast<double>(m) * unit;
    // The obstacle test is the costly one: the patch is first chosen without it, and only when
    // one of its m - 2 faces cuts an obstacle chosen again with every face tested.
    bool testObstacles = false;
    auto folds = [&](std::size_t edge, const Eigen::Vector3d& n) {
        const Eigen::Vector3d& other = across[edge];
        return other.squaredNorm() > 0 && n.dot(other) < -0.5 * n.norm() * other.norm();  // more than 120 degrees
    };
    // The weight of face (i, k, j), i < k < j: its area, infinite for a face that is no proper
    // triangle, plus the penalty for a fold onto a neighbour or a cut obstacle.
    auto weight = [&](std::size_t i, std::size_t k, std::size_t j) {
        if (loop[i] == loop[k] || loop[k] == loop[j] || loop[i] == loop[j]) return kInfinite;
        Eigen::Vector3d n;
        const auto [twiceArea, longest] = shape(points[loop[i]], points[loop[k]], points[loop[j]], &n);
        if (!(longest > 0) || twiceArea < o.minShape * longest) return kInfinite;
        if (o.admissible && !o.admissible({loop[i], loop[k], loop[j]})) return kInfinite;
        double w = 0.5 * twiceArea;
        const bool fold = (k == i + 1 && folds(i, n)) || (j == k + 1 && folds(k, n)) || (i == 0 && j == m - 1 && folds(m - 1, n));
        if (fold || (testObstacles && cuts({loop[i], loop[k], loop[j]}))) w += penalty;
        return w;
    };
    std::vector<double> cost(m * m, 0.0);
    std::vector<std::uint32_t> split(m * m, 0);
    // The dynamic programme over the loop's sub-chains i..j (cost: the least weight of a
    // triangulation of the polygon i, i + 1, ..., j; split: its apex over the chord i-j).
    auto solve = [&] {
        for (std::size_t len = 2; len < m; ++len)
            for (std::size_t i = 0; i + len < m; ++i) {
                const std::size_t j = i + len;
                double best = kInfinite;
                if (allowed[i * m + j])
                    for (std::size_t k = i + 1; k < j; ++k) {
                        if (!allowed[i * m + k] || !allowed[k * m + j]) continue;
                        const double sub = cost[i * m + k] + cost[k * m + j];
                        if (!(sub < best)) continue;
                        const double c = sub + weight(i, k, j);
                        if (c < best) {
                            best = c;
                            split[i * m + j] = static_cast<std::uint32_t>(k);
                        }
                    }
                cost[i * m + j] = best;
            }
        out.faces.clear();
        if (!(cost[m - 1] < kInfinite)) return;
        std::vector<std::pair<std::size_t, std::size_t>> stack{{0, m - 1}};
        while (!stack.empty()) {
            const auto [i, j] = stack.back();
            stack.pop_back();
            if (j < i + 2) continue;
            const std::size_t k = split[i * m + j];
            out.faces.push_back({loop[i], loop[k], loop[j]});  // runs the loop's half-edges
            stack.emplace_back(i, k);
            stack.emplace_back(k, j);
        }
    };
    solve();
    if (out.faces.empty()) return out;
    // A loop of three has one patch, whatever it cuts: not asked (not marked penalized either).
    if (cuts && m > 3 && std::any_of(out.faces.begin(), out.faces.end(), [&](const Triangle& t) { return cuts(t); })) {
        if (m > o.obstacleResolveUpTo) {
            out.closed = out.penalized = true;
            return out;
        }
        testObstacles = true;
        solve();
    }
    out.closed = true;
    out.penalized = cost[m - 1] >= penalty;
    return out;
}

LoopClosingReport closeLoops(std::span<const Eigen::Vector3f> points, std::vector<Triangle>& faces,
                             std::span<const std::vector<std::uint32_t>> loops, const LoopObstacleTest& cuts,
                             const LoopTriangulationOptions& o) {
    LoopClosingReport report;
    if (loops.empty()) return report;
    // Half-edges of the faces, for the fit of each patch: only those that start at a loop
    // vertex are ever looked up (diagonals, loop edges and patch faces join loop vertices).
    std::vector<std::uint8_t> onLoop(points.size(), 0);
    std::size_t loopVertices = 0;
    for (const auto& l : loops)
        for (std::uint32_t v : l) loopVertices += onLoop[v] ? 0 : 1, onLoop[v] = 1;
    HalfEdgeTable halfEdge(8 * loopVertices);
    for (std::uint32_t f = 0; f < faces.size(); ++f)
        for (int k = 0; k < 3; ++k)
            if (onLoop[faces[f][k]]) halfEdge.insert(key(faces[f][k], faces[f][(k + 1) % 3]), f);
    auto isEdge = [&](std::uint32_t a, std::uint32_t b) { return halfEdge.contains(key(a, b)) || halfEdge.contains(key(b, a)); };
    std::vector<Triangle> patchFaces;  // of the loop being closed, appended to `faces` when it all fits
    auto neighbour = [&](std::uint32_t a, std::uint32_t b) -> Eigen::Vector3f {
        // The face beside a patch face that runs a -> b runs b -> a.
        const std::uint32_t* f = halfEdge.find(key(b, a));
        if (!f) return Eigen::Vector3f::Zero();
        const Triangle& t = *f < faces.size() ? faces[*f] : patchFaces[*f - faces.size()];
        return (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]);
    };
    std::vector<std::uint32_t> loop;
    for (std::size_t l = 0; l < loops.size(); ++l) {
        const auto& given = loops[l];
        if (given.size() > o.maxEdges) {
            ++report.tooLong;
            report.open.push_back(l);
            continue;
        }
        // Run against the faces beside the loop: a face runs b -> a beside the loop's a -> b.
        loop = given;
        std::size_t forward = 0, backward = 0;
        for (std::size_t i = 0; i < loop.size(); ++i) {
            const std::uint32_t a = loop[i], b = loop[(i + 1) % loop.size()];
            forward += halfEdge.contains(key(b, a)) ? 1 : 0;
            backward += halfEdge.contains(key(a, b)) ? 1 : 0;
        }
        if (backward > forward) std::reverse(loop.begin(), loop.end());
        // A loop through a vertex twice is closed as its simple pieces (each a disc; the
        // vertex keeps two fans): one patch over the whole walk would join the vertex's two
        // copies to the same neighbour, an edge with four faces.
        patchFaces.clear();
        bool fits = true, penalized = false;
        for (const std::vector<std::uint32_t>& piece : simpleLoops(loop)) {
            if (piece.size() < 3) continue;  // an edge walked there and back: no area to close
            const LoopPatch patch = triangulateLoop(points, piece, isEdge, neighbour, cuts, o);
            // The patch must fit: no half-edge twice (the loop's own edges are free in its direction).
            fits = patch.closed;
            for (const Triangle& t : patch.faces)
                for (int k = 0; k < 3 && fits; ++k) fits = !halfEdge.contains(key(t[k], t[(k + 1) % 3]));
            if (!fits) break;
            penalized = penalized || patch.penalized;
            for (const Triangle& t : patch.faces) {
                const auto f = static_cast<std::uint32_t>(faces.size() + patchFaces.size());
                patchFaces.push_back(t);
                for (int k = 0; k < 3; ++k) halfEdge.insert(key(t[k], t[(k + 1) % 3]), f);
            }
        }
        if (!fits) {
            // All or nothing: the pieces closed so far go again.
            for (const Triangle& t : patchFaces)
                for (int k = 0; k < 3; ++k) halfEdge.erase(key(t[k], t[(k + 1) % 3]));
            ++report.notClosed;
            report.open.push_back(l);
            continue;
        }
        faces.insert(faces.end(), patchFaces.begin(), patchFaces.end());
        report.penalized += penalized ? 1 : 0;
        report.faces += patchFaces.size();
        ++report.closed;
    }
    return report;
}

}  // namespace lithoscan
