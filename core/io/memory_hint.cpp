#include "io/memory_hint.h"

#include <cstdint>

#include <sys/mman.h>
#include <unistd.h>

namespace lithoscan::io {

void prefault(void* data, std::size_t bytes) noexcept {
    constexpr std::size_t kWorthIt = std::size_t{4} << 20;
    if (!data || bytes < kWorthIt) return;
    static const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
    // Only whole pages inside the allocation, so that no neighbouring memory is affected.
    const auto first = (reinterpret_cast<std::uintptr_t>(data) + page - 1) & ~(page - 1);
    const auto last = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(page - 1);
    if (last <= first) return;
    void* start = reinterpret_cast<void*>(first);
    const std::size_t length = last - first;
#ifdef MADV_HUGEPAGE
    (void)::madvise(start, length, MADV_HUGEPAGE);
#endif
#ifdef MADV_POPULATE_WRITE
    (void)::madvise(start, length, MADV_POPULATE_WRITE);
#endif
}

void resizeCloud(PointCloud& cloud, std::size_t n) {
    cloud.reserve(n);
    prefaultCapacity(cloud.xs());
    prefaultCapacity(cloud.ys());
    prefaultCapacity(cloud.zs());
    if (cloud.hasNormals()) {
        prefaultCapacity(cloud.nxs());
        prefaultCapacity(cloud.nys());
        prefaultCapacity(cloud.nzs());
    }
    if (cloud.hasColors()) prefaultCapacity(cloud.colors());
    if (cloud.hasIntensity()) prefaultCapacity(cloud.intensity());
    if (cloud.hasHeads()) prefaultCapacity(cloud.heads());
    cloud.resize(n);
}

}  // namespace lithoscan::io
