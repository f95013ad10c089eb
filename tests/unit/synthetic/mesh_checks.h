// Independent topology and geometry checks of triangle meshes for the synthetic tests: an edge
// map and vertex links of their own, so that the tests do not trust any library statistics.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mesh/indexed_mesh.h"

namespace lithoscan::test {

struct Topology {
    std::size_t boundaryEdges = 0;     // undirected edges in one face
    std::size_t nonManifoldEdges = 0;  // undirected edges in three or more faces
    std::size_t misorientedEdges = 0;  // edges in two faces that run the same way in both
    std::size_t badVertexLinks = 0;    // vertices whose faces do not form one closed fan
    std::size_t isolatedVertices = 0;
    std::size_t degenerateFaces = 0;   // repeated index or (near) zero area
    std::size_t edges = 0;
    double volume = 0.0;               // signed, positive when oriented outward
};

inline std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) { return (std::uint64_t(a) << 32) | b; }

inline Topology checkTopology(const IndexedMesh& mesh, double minArea = 1e-9) {
    Topology t;
    std::unordered_map<std::uint64_t, int> directed;
    directed.reserve(mesh.triangles.size() * 4);
    std::vector<int> used(mesh.vertices.size(), 0);
    for (const Triangle& f : mesh.triangles) {
        if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) {
            ++t.degenerateFaces;
            continue;
        }
        const Eigen::Vector3d a = mesh.vertices.position(f[0]).cast<double>();
        const Eigen::Vector3d b = mesh.vertices.position(f[1]).cast<double>();
        const Eigen::Vector3d c = mesh.vertices.position(f[2]).cast<double>();
        if (0.5 * (b - a).cross(c - a).norm() < minArea) ++t.degenerateFaces;
        t.volume += a.dot(b.cross(c)) / 6.0;
        for (int k = 0; k < 3; ++k) {
            ++directed[edgeKey(f[k], f[(k + 1) % 3])];
            ++used[f[k]];
        }
    }
    for (const auto& [key, count] : directed) {
        const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key);
        const auto it = directed.find(edgeKey(b, a));
        const int reverse = it == directed.end() ? 0 : it->second;
        if (a > b && reverse > 0) continue;  // count each undirected edge once
        ++t.edges;
        const int total = count + reverse;
        if (total == 1) ++t.boundaryEdges;
        else if (total > 2) ++t.nonManifoldEdges;
        else if (count != 1 || reverse != 1) ++t.misorientedEdges;
    }
    // Vertex links: the edges opposite a vertex, b -> c for each face (v, b, c), must form one
    // cycle through all of them.
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> link(mesh.vertices.size());
    for (const Triangle& f : mesh.triangles) {
        for (int k = 0; k < 3; ++k) link[f[k]].emplace_back(f[(k + 1) % 3], f[(k + 2) % 3]);
    }
    for (std::size_t v = 0; v < link.size(); ++v) {
        if (used[v] == 0) {
            ++t.isolatedVertices;
            continue;
        }
        auto& l = link[v];
        std::sort(l.begin(), l.end());
        bool ok = std::adjacent_find(l.begin(), l.end(), [](auto& x, auto& y) { return x.first == y.first; }) == l.end();
        if (ok) {
            std::size_t steps = 0;
            std::uint32_t at = l.front().first;
            do {
                auto it = std::lower_bound(l.begin(), l.end(), std::make_pair(at, std::uint32_t(0)));
                if (it == l.end() || it->first != at) {
                    ok = false;
                    break;
                }
                at = it->second;
                ++steps;
            } while (at != l.front().first && steps <= l.size());
            ok = ok && steps == l.size();
        }
        if (!ok) ++t.badVertexLinks;
    }
    return t;
}

// Euler characteristic V - E + F over the vertices that faces use.
inline long eulerCharacteristic(const IndexedMesh& mesh, const Topology& t) {
    return static_cast<long>(mesh.vertices.size() - t.isolatedVertices) - static_cast<long>(t.edges) +
           static_cast<long>(mesh.triangles.size());
}

inline Eigen::Vector3d faceNormal(const IndexedMesh& m, std::size_t f) {
    const Triangle& t = m.triangles[f];
    const Eigen::Vector3d a = m.vertices.position(t[0]).cast<double>();
    return (m.vertices.position(t[1]).cast<double>() - a).cross(m.vertices.position(t[2]).cast<double>() - a);
}

inline Eigen::Vector3d faceCentroid(const IndexedMesh& m, std::size_t f) {
    const Triangle& t = m.triangles[f];
    return (m.vertices.position(t[0]) + m.vertices.position(t[1]) + m.vertices.position(t[2])).cast<double>() / 3.0;
}

inline double faceArea(const IndexedMesh& m, std::size_t f) { return 0.5 * faceNormal(m, f).norm(); }

}  // namespace lithoscan::test
