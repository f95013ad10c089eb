#include "mesh/mesh_stats.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include <Eigen/Geometry>
#include <tbb/parallel_sort.h>

namespace lithoscan {
namespace {

struct HalfEdgeRecord {
    std::uint32_t lo, hi;   // undirected key
    bool forward;           // the face runs lo -> hi
    bool operator<(const HalfEdgeRecord& o) const noexcept { return lo != o.lo ? lo < o.lo : hi < o.hi; }
};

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

    std::vector<HalfEdgeRecord> records;
    records.reserve(mesh.triangles.size() * 3);
    std::vector<char> referenced(s.vertices, 0);
    UnionFind components(s.vertices);
    double signedVolume = 0.0;
    for (const Triangle& t : mesh.triangles) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = t[k], b = t[(k + 1) % 3];
            referenced[a] = 1;
            if (a != b) records.push_back({std::min(a, b), std::max(a, b), a < b});
        }
        components.unite(t[0], t[1]);
        components.unite(t[1], t[2]);
        if (isDegenerate(mesh, t)) {
            ++s.degenerateFaces;
            continue;
        }
        const Eigen::Vector3d p0 = mesh.vertices.position(t[0]).cast<double>();
        const Eigen::Vector3d p1 = mesh.vertices.position(t[1]).cast<double>();
        const Eigen::Vector3d p2 = mesh.vertices.position(t[2]).cast<double>();
        s.area += 0.5 * (p1 - p0).cross(p2 - p0).norm();
        signedVolume += p0.dot(p1.cross(p2)) / 6.0;
    }
    s.isolatedVertices = static_cast<std::size_t>(std::count(referenced.begin(), referenced.end(), 0));

    tbb::parallel_sort(records.begin(), records.end());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;
    for (std::size_t i = 0; i < records.size();) {
        std::size_t j = i;
        std::size_t forward = 0;
        while (j < records.size() && records[j].lo == records[i].lo && records[j].hi == records[i].hi) {
            forward += records[j].forward ? 1 : 0;
            ++j;
        }
        const std::size_t uses = j - i;
        ++s.edges;
        if (uses == 1) {
            ++s.boundaryEdges;
            boundary.emplace_back(records[i].lo, records[i].hi);
        } else if (uses == 2) {
            if (forward != 1) ++s.inconsistentEdges;
        } else {
            ++s.nonManifoldEdges;
        }
        i = j;
    }
    s.boundaryLoops = countBoundaryLoops(s.vertices, boundary);

    std::vector<char> seen(s.vertices, 0);
    for (const Triangle& t : mesh.triangles) {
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
