#include "mesh/mesh_stats.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace lithoscan {
namespace {

struct UnionFind {
    std::vector<std::uint32_t> parent;
    explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    std::uint32_t find(std::uint32_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    }
    void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

bool isDegenerate(const IndexedMesh& m, const Triangle& t) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
    const Eigen::Vector3d a = m.vertices.position(t[0]).cast<double>();
    const Eigen::Vector3d b = m.vertices.position(t[1]).cast<double>();
    const Eigen::Vector3d c = m.vertices.position(t[2]).cast<double>();
    const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    // Collinear to float precision: twice the area is tiny against the longest edge squared.
    return (b - a).cross(c - a).norm() <= 1e-9 * longest || longest == 0.0;
}

// Walks the boundary edges as chains; every edge is used once.
std::size_t countBoundaryLoops(std::size_t vertexCount, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
    if (edges.empty()) return 0;
    std::vector<std::uint32_t> start(vertexCount + 1, 0);
    for (const auto& [a, b] : edges) { ++start[a + 1]; ++start[b + 1]; }
    for (std::size_t v = 0; v < vertexCount; ++v) start[v + 1] += start[v];
    std::vector<std::uint32_t> incident(start[vertexCount]);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t e = 0; e < edges.size(); ++e) {
        incident[fill[edges[e].first]++] = e;
        incident[fill[edges[e].second]++] = e;
    }
    std::vector<char> used(edges.size(), 0);
    std::vector<std::uint32_t> cursor(start.begin(), start.end() - 1);
    auto nextUnused = [&](std::uint32_t v) -> std::int64_t {
        while (cursor[v] < start[v + 1]) {
            const std::uint32_t e = incident[cursor[v]];
            if (!used[e]) return e;
            ++cursor[v];
        }
        return -1;
    };
    // Chains that end at a vertex of odd boundary degree are walked first, from that end, so
    // that an open chain counts once. A walk that comes back to a vertex already on its path
    // has closed a loop, which is counted and cut off: two holes that touch at one vertex are
    // two loops.
    std::vector<std::uint32_t> seeds;
    for (std::uint32_t v = 0; v < vertexCount; ++v)
        if ((start[v + 1] - start[v]) % 2 == 1) seeds.push_back(v);
    for (std::uint32_t e = 0; e < edges.size(); ++e) seeds.push_back(edges[e].first);
    std::vector<char> onPath(vertexCount, 0);
    std::vector<std::uint32_t> path;
    std::size_t loops = 0;
    for (std::uint32_t seed : seeds) {
        std::int64_t e = nextUnused(seed);
        if (e < 0) continue;
        path.assign(1, seed);
        onPath[seed] = 1;
        std::uint32_t v = seed;
        while (e >= 0) {
            used[e] = 1;
            v = edges[e].first == v ? edges[e].second : edges[e].first;
            if (onPath[v]) {
                ++loops;
                while (path.back() != v) {
                    onPath[path.back()] = 0;
                    path.pop_back();
                }
            } else {
                onPath[v] = 1;
                path.push_back(v);
            }
            e = nextUnused(v);
        }
        if (path.size() > 1) ++loops;  // an open chain
        for (std::uint32_t p : path) onPath[p] = 0;
    }
    return loops;
}

}  // namespace

MeshStats computeMeshStats(const IndexedMesh& mesh) {
    MeshStats s;
    s.vertices = mesh.vertices.size();
    s.faces = mesh.triangles.size();
    const auto& faces = mesh.triangles;
    const std::size_t nv = s.vertices;

    // Each undirected edge is listed at its lower vertex, with the way the face runs it, in one
    // array per vertex (counted, then filled): a vertex's few entries sorted on their own find
    // its edges' uses, in parallel, where one sort of all half-edges cost half the command's
    // time on a million points.
    std::vector<std::uint32_t> start(nv + 1, 0);
    std::vector<char> referenced(nv, 0);
    UnionFind components(nv);
    for (const Triangle& t : faces) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = t[k], b = t[(k + 1) % 3];
            referenced[a] = 1;
            if (a != b) ++start[std::min(a, b) + 1];
        }
        components.unite(t[0], t[1]);
        components.unite(t[1], t[2]);
    }
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    // hi << 1 | (the face runs lo -> hi)
    std::vector<std::uint64_t> entry(start[nv]);
    {
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (const Triangle& t : faces)
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t a = t[k], b = t[(k + 1) % 3];
                if (a == b) continue;
                const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
                entry[fill[lo]++] = std::uint64_t{hi} << 1 | (a < b ? 1u : 0u);
            }
    }
    s.isolatedVertices = static_cast<std::size_t>(std::count(referenced.begin(), referenced.end(), 0));

    // Blocks of vertices and of faces, each summed on its own and joined in block order: the
    // figures do not depend on the thread count.
    struct Part {
        std::size_t edges = 0, boundaryEdges = 0, inconsistent = 0, nonManifold = 0;
        std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;
    };
    constexpr std::size_t kBlock = 16384;
    std::vector<Part> parts((nv + kBlock - 1) / kBlock);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, parts.size(), 1), [&](const auto& r) {
        for (std::size_t b = r.begin(); b != r.end(); ++b) {
            Part& part = parts[b];
            for (std::size_t v = b * kBlock; v < std::min(nv, (b + 1) * kBlock); ++v) {
                std::uint64_t* first = entry.data() + start[v];
                std::uint64_t* last = entry.data() + start[v + 1];
                std::sort(first, last);
                for (std::uint64_t* i = first; i != last;) {
                    std::uint64_t* j = i;
                    std::size_t forward = 0;
                    while (j != last && (*j >> 1) == (*i >> 1)) forward += *j++ & 1u;
                    const auto uses = static_cast<std::size_t>(j - i);
                    ++part.edges;
                    if (uses == 1) {
                        ++part.boundaryEdges;
                        part.boundary.emplace_back(static_cast<std::uint32_t>(v), static_cast<std::uint32_t>(*i >> 1));
                    } else if (uses == 2) {
                        if (forward != 1) ++part.inconsistent;
                    } else {
                        ++part.nonManifold;
                    }
                    i = j;
                }
            }
        }
    });
    std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;
    for (const Part& part : parts) {
        s.edges += part.edges;
        s.boundaryEdges += part.boundaryEdges;
        s.inconsistentEdges += part.inconsistent;
        s.nonManifoldEdges += part.nonManifold;
        boundary.insert(boundary.end(), part.boundary.begin(), part.boundary.end());
    }
    std::vector<std::uint64_t>().swap(entry);
    s.boundaryLoops = countBoundaryLoops(nv, boundary);

    struct Sums {
        double area = 0, volume = 0;
        std::size_t degenerate = 0;
    };
    std::vector<Sums> sums((faces.size() + kBlock - 1) / kBlock);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sums.size(), 1), [&](const auto& r) {
        for (std::size_t b = r.begin(); b != r.end(); ++b)
            for (std::size_t f = b * kBlock; f < std::min(faces.size(), (b + 1) * kBlock); ++f) {
                const Triangle& t = faces[f];
                if (isDegenerate(mesh, t)) {
                    ++sums[b].degenerate;
                    continue;
                }
                const Eigen::Vector3d p0 = mesh.vertices.position(t[0]).cast<double>();
                const Eigen::Vector3d p1 = mesh.vertices.position(t[1]).cast<double>();
                const Eigen::Vector3d p2 = mesh.vertices.position(t[2]).cast<double>();
                sums[b].area += 0.5 * (p1 - p0).cross(p2 - p0).norm();
                sums[b].volume += p0.dot(p1.cross(p2)) / 6.0;
            }
    });
    double signedVolume = 0.0;
    for (const Sums& sum : sums) {
        s.area += sum.area;
        signedVolume += sum.volume;
        s.degenerateFaces += sum.degenerate;
    }

    std::vector<char> seen(nv, 0);
    for (const Triangle& t : faces) {
        const std::uint32_t root = components.find(t[0]);
        if (!seen[root]) {
            seen[root] = 1;
            ++s.components;
        }
    }
    if (s.closed() && s.inconsistentEdges == 0) s.volume = signedVolume;
    return s;
}

}  // namespace lithoscan
