// Shared colours (colours.h).
#include "pages/colours.h"

#include <unordered_set>

namespace lithoscan::ui {

LabelColours labelColours(const cat::Legend& legend, const std::vector<std::int32_t>& labels) {
    LabelColours c;
    c.fallback = toRgb(cat::labelColour(legend, 0));
    std::unordered_set<std::int32_t> seen;
    for (const auto& d : legend) seen.insert(d.value);
    for (std::int32_t v : labels) seen.insert(v);
    seen.insert(-1);
    for (std::int32_t v : seen) c.colours[v] = toRgb(cat::labelColour(legend, v));
    return c;
}

}  // namespace lithoscan::ui
