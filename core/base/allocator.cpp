#include "base/allocator.h"

#include <malloc.h>

namespace lithoscan {

void keepFreedMemoryForReuse() noexcept {
#if defined(__GLIBC__)
    // Large blocks come from the heap (up to 1 GiB; larger ones are still mapped on their own)
    // and freed memory at the heap's top stays there up to 1 GiB.
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

}  // namespace lithoscan
