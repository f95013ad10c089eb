// Axis-aligned bounding box in millimetres.
#pragma once

#include <limits>

#include <Eigen/Core>

namespace lithoscan {

struct Aabb {
    Eigen::Vector3f min{std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                        std::numeric_limits<float>::max()};
    Eigen::Vector3f max{std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest(),
                        std::numeric_limits<float>::lowest()};

    bool empty() const noexcept { return (min.array() > max.array()).any(); }
    void extend(const Eigen::Vector3f& p) noexcept {
        min = min.cwiseMin(p);
        max = max.cwiseMax(p);
    }
    void extend(const Aabb& o) noexcept {
        min = min.cwiseMin(o.min);
        max = max.cwiseMax(o.max);
    }
    Eigen::Vector3f size() const noexcept { return empty() ? Eigen::Vector3f::Zero() : Eigen::Vector3f(max - min); }
    Eigen::Vector3f center() const noexcept { return 0.5f * (min + max); }
    float diagonal() const noexcept { return size().norm(); }
    bool contains(const Eigen::Vector3f& p) const noexcept {
        return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
    }
};

}  // namespace lithoscan
