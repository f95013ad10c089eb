#include "geometry/radix_sort.h"

#include <algorithm>

namespace lithoscan {

void radixSortByKey(KeyedIndices& items, int keyBits) {
    if (items.size() < 2) return;
    KeyedIndices other(items.size());
    std::vector<std::uint32_t> start(65537);
    for (int shift = 0; shift < keyBits; shift += 16) {
        std::fill(start.begin(), start.end(), 0u);
        for (const KeyedIndex& k : items) ++start[((k.key >> shift) & 0xffff) + 1];
        if (start[1] == items.size()) continue;  // every digit 0: this pass would change nothing
        for (std::size_t d = 0; d < 65536; ++d) start[d + 1] += start[d];
        for (const KeyedIndex& k : items) other[start[(k.key >> shift) & 0xffff]++] = k;
        items.swap(other);
    }
}

}  // namespace lithoscan
