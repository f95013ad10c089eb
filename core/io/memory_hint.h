// Backing large fresh allocations with memory before they are filled. A first write to a page
// costs a page fault; filling a ten-million-point cloud (240 MB) takes 60,000 of them. Measured
// on the development VM, where a fault is expensive (~18 us): first-touch memset of 240 MB took
// 1.10 s; after madvise(MADV_HUGEPAGE) and madvise(MADV_POPULATE_WRITE, Linux 5.14) it took
// 0.04 s. On bare metal the gain is smaller but still there. Both calls are hints: where the
// kernel refuses them nothing changes but the speed.
#pragma once

#include <cstddef>
#include <vector>

#include "geometry/point_cloud.h"

namespace lithoscan::io {

// Hints for [data, data + bytes); ranges under a few megabytes are left alone.
void prefault(void* data, std::size_t bytes) noexcept;

template <class T>
void prefaultCapacity(std::vector<T>& v) noexcept {
    prefault(v.data(), v.capacity() * sizeof(T));
}

// cloud.resize(n) with the channels' memory backed first.
void resizeCloud(PointCloud& cloud, std::size_t n);

}  // namespace lithoscan::io
