#include "repair/spike_guard.h"

#include <cmath>
#include <numbers>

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

HolePatch fillHoleGuarded(const IndexedMesh& mesh, const VertexFaces& around, const Hole& hole,
                          const HolePatchOptions& options) {
    if (!options.coupling.curve.follow || !holeHasSpike(mesh, hole)) return fillHole(mesh, around, hole, options);
    HolePatchOptions straight = options;
    straight.coupling.curve.follow = false;
    return fillHole(mesh, around, hole, straight);
}

}  // namespace lithoscan
