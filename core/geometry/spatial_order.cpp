#include "geometry/spatial_order.h"

#include "geometry/radix_sort.h"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace lithoscan {

std::vector<std::uint32_t> mortonOrder(const PointCloud& cloud) {
    const std::size_t n = cloud.size();
    const Aabb box = cloud.bounds();
    const Eigen::Vector3f extent = box.size().cwiseMax(Eigen::Vector3f::Constant(1e-6f));
    auto spread = [](std::uint64_t x) {  // 21 bits -> every third of 63
        x &= 0x1fffff;
        x = (x | x << 32) & 0x1f00000000ffffULL;
        x = (x | x << 16) & 0x1f0000ff0000ffULL;
        x = (x | x << 8) & 0x100f00f00f00f00fULL;
        x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
        x = (x | x << 2) & 0x1249249249249249ULL;
        return x;
    };
    KeyedIndices keys(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8192), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const Eigen::Vector3f q = (cloud.position(i) - box.min).cwiseQuotient(extent) * 2097151.f;
            const std::uint64_t code = spread(static_cast<std::uint64_t>(q.x())) |
                                       spread(static_cast<std::uint64_t>(q.y())) << 1 |
                                       spread(static_cast<std::uint64_t>(q.z())) << 2;
            keys[i] = {code, static_cast<std::uint32_t>(i)};
        }
    });
    // Stable, so points with the same code stay in index order.
    radixSortByKey(keys);
    std::vector<std::uint32_t> order(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 65536), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) order[i] = keys[i].index;
    });
    return order;
}

}  // namespace lithoscan
