#include "mesh/orientation.h"

#include "mesh/vertex_parts.h"

#include "base/error.h"

#include <algorithm>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

namespace lithoscan {
namespace {

struct EdgeUse {
    std::uint32_t lo, hi, face;
    bool operator<(const EdgeUse& o) const noexcept {
        return lo != o.lo ? lo < o.lo : (hi != o.hi ? hi < o.hi : face < o.face);
    }
};

// True when face f runs the edge a -> b.
bool runs(const Triangle& t, std::uint32_t a, std::uint32_t b) {
    for (int k = 0; k < 3; ++k)
        if (t[k] == a && t[(k + 1) % 3] == b) return true;
    return false;
}

}  // namespace

FaceAdjacency faceAdjacency(const std::vector<Triangle>& faces) {
    const std::size_t nf = faces.size();
    std::vector<EdgeUse> uses;
    uses.reserve(nf * 3);
    for (std::uint32_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = faces[f][k], b = faces[f][(k + 1) % 3];
            uses.push_back({std::min(a, b), std::max(a, b), f});
        }
    tbb::parallel_sort(uses.begin(), uses.end());
    FaceAdjacency adjacency;
    for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i + 1;
        while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
        if (j - i == 2) adjacency.pairs.emplace_back(uses[i].face, uses[i + 1].face);
        if (j - i == 1) adjacency.single.push_back({uses[i].face, uses[i].lo, uses[i].hi});
        i = j;
    }
    return adjacency;
}

OrientationReport makeOrientationConsistent(std::vector<Triangle>& faces) {
    return makeOrientationConsistent(faces, faceAdjacency(faces));
}

namespace {

// Agreeing faces run their shared edge in opposite directions.
bool sharedEdgeAgrees(const Triangle& a, const Triangle& b) {
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t x = a[k], y = a[(k + 1) % 3];
        const bool hasX = std::find(b.begin(), b.end(), x) != b.end();
        const bool hasY = std::find(b.begin(), b.end(), y) != b.end();
        if (hasX && hasY) return runs(b, y, x);
    }
    return true;
}

// Edges whose faces disagree, counted in blocks.
struct Conflicts {
    std::size_t edges = 0;
    std::vector<std::uint32_t> faces;
};

// Runs check(i, Conflicts&) over `count` items in parallel blocks and joins the blocks in order.
template <class Check>
Conflicts inOrderedBlocks(std::size_t count, Check check) {
    const std::size_t block = 65536, blocks = (count + block - 1) / block;
    std::vector<Conflicts> parts(blocks);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
        for (std::size_t b = r.begin(); b != r.end(); ++b)
            for (std::size_t i = b * block, end = std::min(count, (b + 1) * block); i < end; ++i) check(i, parts[b]);
    });
    Conflicts all;
    for (Conflicts& p : parts) {
        all.edges += p.edges;
        all.faces.insert(all.faces.end(), p.faces.begin(), p.faces.end());
    }
    return all;
}

// Twists: from faces on edges that disagree (given as pairs of faces), a breadth-first search over (face, parity)
// pairs, parity counting the disagreeing edges crossed, for a short cycle of faces back to the
// face with odd parity, along which the orientation turns over. On it, the edge where the
// surface folds most (the two faces, made to agree, facing most apart) is the twist: both
// faces there are cut out. Searches are bounded (a face on a line of disagreement far from
// any twist finds none) and do not cross faces already cut. Returns the faces cut.
template <class ForNeighbours, class Agrees>
std::size_t cutTwists(const std::vector<std::uint32_t>& conflicting, const std::vector<Triangle>& faces,
                      std::span<const Eigen::Vector3f> p, ForNeighbours forNeighbours, Agrees agrees,
                      std::vector<std::uint8_t>& twisted) {
    constexpr std::size_t kLargestSearch = 4096;  // (face, parity) pairs: a disc of ~25 faces' radius
    auto normal = [&](std::uint32_t f) -> Eigen::Vector3f {
        const Triangle& t = faces[f];
        return (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).normalized();
    };
    // The edges that disagree form lines on the surface, and a line ends only at a twist (a
    // line across orientable surface can be moved but not ended): the searches start from the
    // faces at the vertices where an odd number of those edges meet.
    std::unordered_map<std::uint32_t, std::uint32_t> ends;  // vertex -> disagreeing edges at it
    auto sharedCorners = [&](std::uint32_t a, std::uint32_t b, auto&& visit) {
        for (std::uint32_t v : faces[a])
            if (std::find(faces[b].begin(), faces[b].end(), v) != faces[b].end()) visit(v);
    };
    for (std::size_t i = 0; i + 1 < conflicting.size(); i += 2)
        sharedCorners(conflicting[i], conflicting[i + 1], [&](std::uint32_t v) { ++ends[v]; });
    std::vector<std::uint32_t> sorted;
    for (std::size_t i = 0; i + 1 < conflicting.size(); i += 2)
        sharedCorners(conflicting[i], conflicting[i + 1], [&](std::uint32_t v) {
            if (ends[v] % 2 == 1) {
                sorted.push_back(conflicting[i]);
                sorted.push_back(conflicting[i + 1]);
            }
        });
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    std::unordered_map<std::uint64_t, std::uint64_t> from;  // node -> the node it was reached from
    std::vector<std::uint64_t> queue;
    std::size_t cut = 0;
    for (std::uint32_t start : sorted) {
        if (twisted[start]) continue;
        from.clear();
        queue.assign({2ull * start});
        from.emplace(2ull * start, 2ull * start);
        const std::uint64_t goal = 2ull * start + 1;
        bool found = false;
        for (std::size_t head = 0; head < queue.size() && !found && queue.size() < kLargestSearch; ++head) {
            const std::uint64_t node = queue[head];
            const auto f = static_cast<std::uint32_t>(node / 2);
            const std::uint64_t parity = node % 2;
            forNeighbours(f, [&](std::uint32_t g, int slot) {
                if (found || twisted[g]) return;
                const std::uint64_t next = 2ull * g + (parity ^ (agrees(f, g, slot) ? 0u : 1u));
                if (!from.emplace(next, node).second) return;
                if (next == goal) found = true;
                else queue.push_back(next);
            });
        }
        if (!found) continue;
        // Walk the cycle back and pick its most folded edge.
        float worst = 2.f;
        std::uint32_t a = start, b = start;
        for (std::uint64_t node = goal; node != 2ull * start;) {
            const std::uint64_t prev = from[node];
            const auto g = static_cast<std::uint32_t>(node / 2), f = static_cast<std::uint32_t>(prev / 2);
            const float sign = (node % 2) == (prev % 2) ? 1.f : -1.f;  // -1: they disagree as they stand
            const float facing = sign * normal(f).dot(normal(g));
            if (facing < worst) {
                worst = facing;
                a = f;
                b = g;
            }
            node = prev;
        }
        twisted[a] = twisted[b] = 1;
        cut += a == b ? 1 : 2;
    }
    return cut;
}

// Breadth-first over each part, flipping faces to agree with the one they were reached from;
// then the edges whose faces still disagree, and the borders as directed half-edges.
// `forNeighbours(f, visit)` calls visit(g, slot) for each face g across an edge of f, where
// slot is the edge's corner in f as the faces came (see `across`), or -1 when not known;
// `forPairs(check)` calls check(a, b, slot) for each pair of faces on an edge, in parallel
// blocks. `component`, when given, gets each face's part.
template <class ForNeighbours, class ForPairs>
OrientationReport orientByFlooding(std::vector<Triangle>& faces, ForNeighbours forNeighbours, ForPairs forPairs,
                                   const std::vector<FaceAdjacency::Single>& single,
                                   std::vector<std::uint32_t>* component,
                                   std::span<const Eigen::Vector3f> positions = {}) {
    OrientationReport report;
    const std::size_t nf = faces.size();
    // 1 as it came, 2 flipped (corners 1 and 2 swapped).
    std::vector<std::uint8_t> state(nf, 1);
    if (component) component->assign(nf, 0);
    // Whether g agrees with f across f's edge `slot`: f runs a -> b there, g must run b -> a.
    // A slot names corners as the faces came; a flipped face (c0, c2, c1) came as (t0, t2, t1).
    auto agrees = [&](std::uint32_t f, std::uint32_t g, int slot) {
        if (slot < 0) return sharedEdgeAgrees(faces[f], faces[g]);
        const Triangle& t = faces[f];
        std::uint32_t a = t[slot], b = t[(slot + 1) % 3];
        if (state[f] == 2) {
            const Triangle came = {t[0], t[2], t[1]};
            a = came[(slot + 1) % 3];
            b = came[slot];
        }
        return runs(faces[g], b, a);
    };
    std::vector<std::uint8_t> twisted;  // faces cut out at twists (see below); empty: none
    // Each part from its lowest face, breadth-first; faces cut at twists are left out. The
    // faces come in blocks (in the order of their corners, which the callers keep spatial),
    // flooded in parallel within each block; the pieces a part leaves in the blocks are then
    // joined across the blocks' seams, each piece flipped whole where its neighbour across a
    // seam disagrees with it. On a surface that can be oriented this is the serial flood's
    // result; where it cannot, the edges left disagreeing are where a seam or a front met.
    auto flood = [&] {
        constexpr std::size_t kBlock = 65536;
        const std::size_t blocks = (nf + kBlock - 1) / kBlock;
        auto cut = [&](std::uint32_t f) { return !twisted.empty() && twisted[f]; };
        constexpr std::uint32_t kNone = UINT32_MAX;
        std::vector<std::uint32_t> piece(nf, kNone);  // the lowest face of f's piece in its block
        struct Seam {
            std::uint32_t a, b;  // two pieces
            bool agree;          // whether their faces across the seam agree as they stand
        };
        std::vector<std::vector<Seam>> seams(blocks);
        std::vector<std::size_t> flipped(blocks, 0);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
            std::vector<std::uint32_t> queue;
            for (std::size_t b = r.begin(); b != r.end(); ++b) {
                const auto lo = static_cast<std::uint32_t>(b * kBlock);
                const auto hi = static_cast<std::uint32_t>(std::min(nf, (b + 1) * kBlock));
                for (std::uint32_t seed = lo; seed < hi; ++seed) {
                    if (cut(seed) || piece[seed] != kNone) continue;
                    piece[seed] = seed;
                    queue.assign({seed});
                    for (std::size_t head = 0; head < queue.size(); ++head) {
                        const std::uint32_t f = queue[head];
                        forNeighbours(f, [&](std::uint32_t g, int slot) {
                            if (g < lo || g >= hi || cut(g) || piece[g] != kNone) return;
                            piece[g] = seed;
                            if (!agrees(f, g, slot)) {
                                std::swap(faces[g][1], faces[g][2]);
                                state[g] = state[g] == 2 ? 1 : 2;
                                ++flipped[b];
                            }
                            queue.push_back(g);
                        });
                    }
                }
            }
        });
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
            for (std::size_t b = r.begin(); b != r.end(); ++b) {
                const auto lo = static_cast<std::uint32_t>(b * kBlock);
                const auto hi = static_cast<std::uint32_t>(std::min(nf, (b + 1) * kBlock));
                for (std::uint32_t f = lo; f < hi; ++f) {
                    if (cut(f)) continue;
                    forNeighbours(f, [&](std::uint32_t g, int slot) {
                        if (g < hi || cut(g)) return;  // each seam edge once, from its lower block
                        seams[b].push_back({piece[f], piece[g], agrees(f, g, slot)});
                    });
                }
            }
        });
        // Pieces joined in seam order (blocks, then faces), with the parity of each piece to the
        // lowest of its part; a seam that closes a cycle the wrong way is left disagreeing.
        std::vector<std::uint32_t> parent(nf, kNone);
        std::vector<std::uint8_t> parity(nf, 0);  // to the parent
        for (std::uint32_t f = 0; f < nf; ++f)
            if (piece[f] == f) parent[f] = f;
        auto find = [&](std::uint32_t x) {
            std::uint8_t p = 0;
            std::uint32_t top = x;
            while (parent[top] != top) {
                p ^= parity[top];
                top = parent[top];
            }
            for (std::uint8_t px = p; parent[x] != x;) {  // path compression
                const std::uint32_t next = parent[x];
                const std::uint8_t pn = px ^ parity[x];
                parent[x] = top;
                parity[x] = px;
                x = next;
                px = pn;
            }
            return std::pair{top, p};
        };
        for (const auto& list : seams)
            for (const Seam& s : list) {
                const auto [ra, pa] = find(s.a);
                const auto [rb, pb] = find(s.b);
                const std::uint8_t across = s.agree ? 0 : 1;
                if (ra == rb) continue;
                const std::uint32_t low = std::min(ra, rb), high = std::max(ra, rb);
                parent[high] = low;  // a part's root is its lowest face
                parity[high] = pa ^ pb ^ across;
            }
        // Each piece's flip and part, then every face's, in parallel.
        std::vector<std::uint8_t> flip(nf, 0);
        std::vector<std::uint32_t> partOf(nf, kNone);
        report.components = 0;
        for (std::uint32_t f = 0; f < nf; ++f) {
            if (piece[f] != f) continue;
            const auto [root, p] = find(f);
            flip[f] = p;
            if (root == f) partOf[f] = static_cast<std::uint32_t>(report.components++);
        }
        for (std::uint32_t f = 0; f < nf; ++f)
            if (piece[f] == f) partOf[f] = partOf[parent[f]];
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
            for (std::size_t b = r.begin(); b != r.end(); ++b) {
                for (std::size_t f = b * kBlock, end = std::min(nf, (b + 1) * kBlock); f < end; ++f) {
                    if (piece[f] == kNone) continue;
                    if (component) (*component)[f] = partOf[piece[f]];
                    if (!flip[piece[f]]) continue;
                    std::swap(faces[f][1], faces[f][2]);
                    state[f] = state[f] == 2 ? 1 : 2;
                    ++flipped[b];
                }
            }
        });
        for (std::size_t n : flipped) report.flippedFaces += n;
        // A face cut at a twist is a part of its own.
        for (std::uint32_t f = 0; f < nf && !twisted.empty(); ++f)
            if (twisted[f] && component) (*component)[f] = static_cast<std::uint32_t>(report.components++);
    };
    flood();
    // The check reads faces only: blocks in parallel, joined in order.
    auto check = [&] {
        return forPairs([&](std::uint32_t a, std::uint32_t b, int slot, Conflicts& out) {
            if (!twisted.empty() && (twisted[a] || twisted[b])) return;
            if (!agrees(a, b, slot)) {
                ++out.edges;
                out.faces.push_back(a);
                out.faces.push_back(b);
            }
        });
    };
    Conflicts all = check();
    // A surface twisted somewhere (a few faces where two layers of a reconstruction meet, say)
    // cannot be oriented: the flood's fronts meet where they happen to, and the faces that
    // disagree there run in a line from the twist across smooth surface, every one of them
    // lost to the caller. With the positions, the twist itself is found and cut out instead,
    // and the rest flooded again.
    if (all.edges > 0 && !positions.empty()) {
        twisted.assign(nf, 0);
        constexpr int kRounds = 8;
        // Faces lost: those on disagreeing edges and those cut. A round that loses more than the
        // one before (a cut that was no twist, moving the lines elsewhere) is undone, and the
        // rounds end there.
        auto lost = [&](const Conflicts& c) {
            std::vector<std::uint32_t> f = c.faces;
            std::sort(f.begin(), f.end());
            return static_cast<std::size_t>(std::unique(f.begin(), f.end()) - f.begin()) +
                   static_cast<std::size_t>(std::count(twisted.begin(), twisted.end(), std::uint8_t{1}));
        };
        for (int round = 0; round < kRounds && all.edges > 0; ++round) {
            const std::vector<Triangle> keptFaces = faces;
            const std::vector<std::uint8_t> keptState = state, keptTwisted = twisted;
            std::vector<std::uint32_t> keptComponent;
            if (component) keptComponent = *component;
            const std::size_t keptParts = report.components, keptFlipped = report.flippedFaces, keptLost = lost(all);
            if (cutTwists(all.faces, faces, positions, forNeighbours, agrees, twisted) == 0) break;
            flood();  // again, around the cut faces; state keeps telling how each face came
            Conflicts next = check();
            if (lost(next) >= keptLost) {
                faces = keptFaces;
                state = keptState;
                twisted = keptTwisted;
                if (component) *component = std::move(keptComponent);
                report.components = keptParts;
                report.flippedFaces = keptFlipped;
                break;
            }
            all = std::move(next);
        }
        for (std::uint32_t f = 0; f < nf; ++f)
            if (twisted[f]) {
                all.faces.push_back(f);
                ++report.twistedFaces;
            }
    }
    report.conflictingEdges = all.edges;
    report.conflictingFaces = std::move(all.faces);
    std::sort(report.conflictingFaces.begin(), report.conflictingFaces.end());
    report.conflictingFaces.erase(std::unique(report.conflictingFaces.begin(), report.conflictingFaces.end()),
                                  report.conflictingFaces.end());
    for (const FaceAdjacency::Single& e : single) {
        const bool forward = runs(faces[e.face], e.lo, e.hi);
        report.borderHalfEdges.emplace_back(forward ? e.hi : e.lo, forward ? e.lo : e.hi);
    }
    std::sort(report.borderHalfEdges.begin(), report.borderHalfEdges.end());
    return report;
}

}  // namespace

OrientationReport makeOrientationConsistent(std::vector<Triangle>& faces, const FaceAdjacency& adjacency) {
    const std::size_t nf = faces.size();
    const auto& pairs = adjacency.pairs;
    std::vector<std::uint32_t> start(nf + 1, 0);
    for (const auto& [a, b] : pairs) { ++start[a + 1]; ++start[b + 1]; }
    for (std::size_t f = 0; f < nf; ++f) start[f + 1] += start[f];
    std::vector<std::uint32_t> adj(start[nf]);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& [a, b] : pairs) {
        adj[fill[a]++] = b;
        adj[fill[b]++] = a;
    }
    return orientByFlooding(
        faces,
        [&](std::uint32_t f, auto&& visit) {
            for (std::uint32_t e = start[f]; e < start[f + 1]; ++e) visit(adj[e], -1);
        },
        [&](auto&& check) {
            return inOrderedBlocks(pairs.size(), [&](std::size_t i, Conflicts& out) {
                check(pairs[i].first, pairs[i].second, -1, out);
            });
        },
        adjacency.single, nullptr);
}

OrientationReport makeOrientationConsistent(std::vector<Triangle>& faces, std::span<const std::uint32_t> across,
                                            std::vector<std::uint32_t>* component,
                                            std::span<const Eigen::Vector3f> positions) {
    if (across.size() != 3 * faces.size())
        throw InvalidArgument("makeOrientationConsistent: 3 neighbours per face expected");
    std::vector<FaceAdjacency::Single> single;  // the borders, from the faces as they come
    for (std::uint32_t f = 0; f < faces.size(); ++f)
        for (int k = 0; k < 3; ++k)
            if (across[3 * f + k] == kNoFace) {
                const std::uint32_t a = faces[f][k], b = faces[f][(k + 1) % 3];
                single.push_back({f, std::min(a, b), std::max(a, b)});
            }
    auto isFace = [](std::uint32_t g) { return g != kNoFace && g != kManyFaces; };
    return orientByFlooding(
        faces,
        [&](std::uint32_t f, auto&& visit) {
            for (int k = 0; k < 3; ++k)
                if (isFace(across[3 * f + k])) visit(across[3 * f + k], k);
        },
        [&](auto&& check) {
            return inOrderedBlocks(faces.size(), [&](std::size_t f, Conflicts& out) {
                for (int k = 0; k < 3; ++k) {
                    const std::uint32_t g = across[3 * f + k];
                    if (isFace(g) && f < g) check(static_cast<std::uint32_t>(f), g, k, out);
                }
            });
        },
        single, component, positions);
}

namespace {
std::vector<Eigen::Vector3f> positionsOf(const PointCloud& c) {
    std::vector<Eigen::Vector3f> p(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) p[i] = c.position(i);
    return p;
}
}  // namespace

void orientOutward(IndexedMesh& mesh, std::span<const Eigen::Vector3f> ref) {
    orientOutward(positionsOf(mesh.vertices), mesh.triangles, ref);
}

void orientOutward(std::span<const Eigen::Vector3f> positions, std::vector<Triangle>& faces,
                   std::span<const Eigen::Vector3f> ref) {
    const std::size_t nv = positions.size();
    // Parts: faces connected through shared vertices.
    VertexParts vertexParts(nv, faces);
    std::vector<std::uint32_t> part(faces.size());
    std::vector<std::int64_t> partIndex(nv, -1);
    std::size_t parts = 0;
    for (std::size_t f = 0; f < faces.size(); ++f) {
        const std::uint32_t r = vertexParts.root(faces[f][0]);
        if (partIndex[r] < 0) partIndex[r] = static_cast<std::int64_t>(parts++);
        part[f] = static_cast<std::uint32_t>(partIndex[r]);
    }
    // Each part's score in one pass of sums over its faces (a: area, n: area normal, c: centre):
    //   signed volume about the centroid = sum n.c - (sum a c / sum a) . sum n,
    //   or with reference normals       = sum n.(r0 + r1 + r2).
    // Summed in parallel, in a fixed tree of blocks: the same sums on any number of threads.
    struct Sums {
        double area = 0, nc = 0, nr = 0;
        Eigen::Vector3d ac = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
    };
    using PartSums = std::vector<Sums>;
    // Explicit return type: an Eigen expression of the temporary position would dangle.
    auto corner = [&](const Triangle& t, int k) -> Eigen::Vector3d { return positions[t[k]].cast<double>(); };
    // Each block of faces carries sums for every part: with many parts (a cloud that fell
    // apart into islands) one block, the whole range, does.
    const std::size_t grain = parts <= 64 ? 32768 : std::max<std::size_t>(faces.size(), 1);
    const PartSums sums = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, faces.size(), grain), PartSums(parts),
        [&](const tbb::blocked_range<std::size_t>& r, PartSums acc) {
            for (std::size_t f = r.begin(); f != r.end(); ++f) {
                const Triangle& t = faces[f];
                const Eigen::Vector3d p0 = corner(t, 0), p1 = corner(t, 1), p2 = corner(t, 2);
                const Eigen::Vector3d n = 0.5 * (p1 - p0).cross(p2 - p0);
                const Eigen::Vector3d c = (p0 + p1 + p2) / 3.0;
                Sums& s = acc[part[f]];
                const double a = n.norm();
                s.area += a;
                s.ac += a * c;
                s.n += n;
                s.nc += n.dot(c);
                if (!ref.empty()) s.nr += n.dot((ref[t[0]] + ref[t[1]] + ref[t[2]]).cast<double>());
            }
            return acc;
        },
        [](PartSums x, const PartSums& y) {
            for (std::size_t p = 0; p < x.size(); ++p) {
                x[p].area += y[p].area;
                x[p].ac += y[p].ac;
                x[p].n += y[p].n;
                x[p].nc += y[p].nc;
                x[p].nr += y[p].nr;
            }
            return x;
        });
    std::vector<double> score(parts, 0.0);
    for (std::size_t p = 0; p < parts; ++p) {
        const Sums& s = sums[p];
        if (!ref.empty()) score[p] = s.nr;
        else score[p] = s.nc - (s.area > 0 ? (s.ac / s.area).dot(s.n) : 0.0);
    }
    for (std::size_t f = 0; f < faces.size(); ++f)
        if (score[part[f]] < 0) std::swap(faces[f][1], faces[f][2]);
}

OrientationReport orientFaces(IndexedMesh& mesh, std::span<const Eigen::Vector3f> ref) {
    OrientationReport report = makeOrientationConsistent(mesh.triangles);
    orientOutward(mesh, ref);
    return report;
}

void computeVertexNormals(IndexedMesh& mesh) {
    const std::vector<Eigen::Vector3f> normals = vertexNormals(positionsOf(mesh.vertices), mesh.triangles);
    PointCloud& v = mesh.vertices;
    v.enableNormals();
    for (std::size_t i = 0; i < v.size(); ++i) v.setNormal(i, normals[i]);
}

std::vector<Eigen::Vector3f> vertexNormals(std::span<const Eigen::Vector3f> p, const std::vector<Triangle>& faces) {
    std::vector<Eigen::Vector3f> acc(p.size(), Eigen::Vector3f::Zero());
    for (const Triangle& t : faces) {
        const Eigen::Vector3f n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
        for (std::uint32_t i : t) acc[i] += n;
    }
    for (Eigen::Vector3f& a : acc) {
        const float len = a.norm();
        a = len > 0 ? Eigen::Vector3f(a / len) : Eigen::Vector3f::UnitZ();
    }
    return acc;
}

}  // namespace lithoscan
