#include "repair/spike_guard.h"

#include "repair/self_intersection.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace lithoscan {

bool holeHasSpike(const IndexedMesh& mesh, const Hole& hole, float degrees) {
    const std::size_t m = hole.loop.size();
    if (m < 3) return false;
    const float cosLimit = std::cos(degrees * std::numbers::pi_v<float> / 180.f);
    for (std::size_t i = 0; i < m; ++i) {
        const Eigen::Vector3f p = mesh.vertices.position(hole.loop[(i + m - 1) % m]);
        const Eigen::Vector3f v = mesh.vertices.position(hole.loop[i]);
        const Eigen::Vector3f n = mesh.vertices.position(hole.loop[(i + 1) % m]);
        const Eigen::Vector3f a = p - v, b = n - v;
        const float len = a.norm() * b.norm();
        if (len > 0.f && a.dot(b) > cosLimit * len) return true;
    }
    return false;
}

std::size_t patchIntersections(const IndexedMesh& mesh, const VertexFaces& around, const Hole& hole,
                               const HolePatch& patch) {
    // A small mesh of its own: the faces about the border, then the patch's.
    IndexedMesh local;
    std::unordered_map<std::uint32_t, std::uint32_t> id;  // mesh vertex -> local
    auto localOf = [&](std::uint32_t v) {
        if (v & kNewVertex) return static_cast<std::uint32_t>(v & ~kNewVertex);  // placed after, below
        const auto [it, added] = id.emplace(v, static_cast<std::uint32_t>(id.size()));
        return it->second;
    };
    std::vector<std::uint32_t> ringFaces;
    for (std::uint32_t v : hole.loop)
        for (std::uint32_t f : around.of(v)) ringFaces.push_back(f);
    std::sort(ringFaces.begin(), ringFaces.end());
    ringFaces.erase(std::unique(ringFaces.begin(), ringFaces.end()), ringFaces.end());
    std::vector<Triangle> faces;
    for (std::uint32_t f : ringFaces) {
        const Triangle& t = mesh.triangles[f];
        faces.push_back({localOf(t[0]), localOf(t[1]), localOf(t[2])});
    }
    for (const Triangle& t : patch.faces)
        for (std::uint32_t v : t)
            if (!(v & kNewVertex)) localOf(v);
    const auto firstNew = static_cast<std::uint32_t>(id.size());
    const std::size_t firstPatchFace = faces.size();
    for (const Triangle& t : patch.faces) {
        Triangle u;
        for (int k = 0; k < 3; ++k) u[k] = (t[k] & kNewVertex) ? firstNew + (t[k] & ~kNewVertex) : id.at(t[k]);
        faces.push_back(u);
    }
    std::vector<Eigen::Vector3f> positions(firstNew + patch.newPoints.size());
    for (const auto& [v, l] : id) positions[l] = mesh.vertices.position(v);
    for (std::size_t i = 0; i < patch.newPoints.size(); ++i) positions[firstNew + i] = patch.newPoints[i];
    for (const Eigen::Vector3f& p : positions) local.vertices.addPoint(p);
    local.triangles = std::move(faces);
    std::vector<std::uint32_t> mine(local.triangles.size() - firstPatchFace);
    for (std::size_t i = 0; i < mine.size(); ++i) mine[i] = static_cast<std::uint32_t>(firstPatchFace + i);
    return findSelfIntersections(local, mine).pairs;
}

HolePatch fillHoleGuarded(const IndexedMesh& mesh, const VertexFaces& around, const Hole& hole,
                          const HolePatchOptions& options) {
    HolePatch patch = fillHole(mesh, around, hole, options);
    if (!options.coupling.curve.follow || !patch.closed() || !holeHasSpike(mesh, hole)) return patch;
    const std::size_t withCurves = patchIntersections(mesh, around, hole, patch);
    if (withCurves == 0) return patch;
    HolePatchOptions straight = options;
    straight.coupling.curve.follow = false;
    HolePatch other = fillHole(mesh, around, hole, straight);
    if (other.closed() && patchIntersections(mesh, around, hole, other) < withCurves) return other;
    return patch;
}

}  // namespace lithoscan
