#include "repair/hole_band.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "geometry/knn_index.h"

namespace lithoscan::repair {
namespace {

// The largest distance from a vertex of `from` to its nearest vertex of `to` (early out above `limit`).
float farthestNearest(std::span<const Eigen::Vector3f> from, std::span<const Eigen::Vector3f> to, float limit) {
    const KnnIndex index(to);
    std::vector<Neighbor> near;
    float worst = 0;
    for (const Eigen::Vector3f& p : from) {
        index.knn(p, 1, near);
        if (near.empty()) return std::numeric_limits<float>::max();
        worst = std::max(worst, std::sqrt(near[0].squaredDistance));
        if (worst > limit) break;
    }
    return worst;
}

}  // namespace

bool runSideBySide(std::span<const Eigen::Vector3f> a, std::span<const Eigen::Vector3f> b, float la, float lb, double diameterA,
                   double diameterB, const BandOptions& o) {
    if (a.size() < 3 || b.size() < 3) return false;
    const float limit = o.maxWidth * 0.5f * (la + lb);
    const float width = std::max(farthestNearest(a, b, limit), farthestNearest(b, a, limit));
    if (width > limit) return false;
    const double across = o.minLengthOverWidth * std::max(width, 0.5f * (la + lb));
    return diameterA >= across && diameterB >= across;
}

}  // namespace lithoscan::repair
