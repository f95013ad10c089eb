#include "repair/patch_obstacles.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "repair/self_intersection.h"

namespace lithoscan {
namespace {

Triangle sorted3(Triangle t) {
    std::sort(t.begin(), t.end());
    return t;
}

}  // namespace

std::uint64_t PatchObstacles::key(int x, int y, int z) const {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x) & 0x1fffffu) << 42) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(y) & 0x1fffffu) << 21) |
           static_cast<std::uint64_t>(static_cast<std::uint32_t>(z) & 0x1fffffu);
}

PatchObstacles::PatchObstacles(std::span<const Eigen::Vector3f> points, std::span<const Triangle> faces, float cell)
    : points_(points), faces_(faces), inv_(cell > 0.f ? 1.f / cell : 1.f) {
    lo_ = Eigen::Vector3f::Constant(1e30f), hi_ = Eigen::Vector3f::Constant(-1e30f);
    std::vector<std::pair<std::uint64_t, std::uint32_t>> entries;
    entries.reserve(2 * faces.size());
    for (std::uint32_t f = 0; f < faces.size(); ++f) {
        const Triangle& t = faces[f];
        Eigen::Vector3f a = points[t[0]], b = a;
        for (int k = 1; k < 3; ++k) a = a.cwiseMin(points[t[k]]), b = b.cwiseMax(points[t[k]]);
        lo_ = lo_.cwiseMin(a), hi_ = hi_.cwiseMax(b);
        const Eigen::Vector3i c0 = (a * inv_).array().floor().cast<int>(), c1 = (b * inv_).array().floor().cast<int>();
        for (int x = c0.x(); x <= c1.x(); ++x)
            for (int y = c0.y(); y <= c1.y(); ++y)
                for (int z = c0.z(); z <= c1.z(); ++z) entries.emplace_back(key(x, y, z), f);
    }
    std::sort(entries.begin(), entries.end());
    face_.reserve(entries.size());
    for (std::size_t i = 0; i < entries.size(); ++i) {
        if (i == 0 || entries[i].first != entries[i - 1].first) {
            keys_.push_back(entries[i].first);
            start_.push_back(static_cast<std::uint32_t>(face_.size()));
        }
        face_.push_back(entries[i].second);
    }
    start_.push_back(static_cast<std::uint32_t>(face_.size()));
}

bool PatchObstacles::cuts(const Triangle& t) const {
    if (keys_.empty()) return false;
    Eigen::Vector3f a = points_[t[0]], b = a;
    for (int k = 1; k < 3; ++k) a = a.cwiseMin(points_[t[k]]), b = b.cwiseMax(points_[t[k]]);
    // Most of a patch lies away from its border: one box test and no cell looked up.
    if ((a.array() > hi_.array()).any() || (b.array() < lo_.array()).any()) return false;
    const Eigen::Vector3i c0 = (a * inv_).array().floor().cast<int>(), c1 = (b * inv_).array().floor().cast<int>();
    const std::array<Eigen::Vector3d, 3> pt{points_[t[0]].cast<double>(), points_[t[1]].cast<double>(),
                                            points_[t[2]].cast<double>()};
    // A face in several cells is tested once per cell it shares with t: few cells, so no set.
    std::uint32_t lastTested = UINT32_MAX;
    for (int x = c0.x(); x <= c1.x(); ++x)
        for (int y = c0.y(); y <= c1.y(); ++y)
            for (int z = c0.z(); z <= c1.z(); ++z) {
                const auto it = std::lower_bound(keys_.begin(), keys_.end(), key(x, y, z));
                if (it == keys_.end() || *it != key(x, y, z)) continue;
                const std::size_t c = static_cast<std::size_t>(it - keys_.begin());
                for (std::uint32_t i = start_[c]; i < start_[c + 1]; ++i) {
                    const std::uint32_t f = face_[i];
                    if (f == lastTested) continue;
                    lastTested = f;
                    const Triangle& u = faces_[f];
                    // The same three vertices: the face itself, which the assembly already
                    // refuses as a duplicate; not an obstacle to itself.
                    if (sorted3(u) == sorted3(t)) continue;
                    const std::array<Eigen::Vector3d, 3> pu{points_[u[0]].cast<double>(), points_[u[1]].cast<double>(),
                                                            points_[u[2]].cast<double>()};
                    if (facesIntersect(t, pt, u, pu)) return true;
                }
            }
    return false;
}

}  // namespace lithoscan
