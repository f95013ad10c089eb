// Colours the pages share: a label legend as the viewport's LabelColours, and group colours.
#pragma once

#include <cstdint>
#include <vector>

#include <QColor>

#include "catalogue/labels.h"
#include "viewport/colour.h"

namespace lithoscan::ui {

inline Rgb toRgb(std::uint32_t rgb) {
    return {static_cast<std::uint8_t>(rgb >> 16), static_cast<std::uint8_t>(rgb >> 8), static_cast<std::uint8_t>(rgb)};
}
inline QColor toQColor(std::uint32_t rgb) { return QColor::fromRgb(rgb & 0xffffffu); }

// The colour of every label value that occurs in `labels` or the legend.
LabelColours labelColours(const cat::Legend& legend, const std::vector<std::int32_t>& labels);

// A distinct colour per group number (the scar palette, which repeats after a dozen).
inline Rgb groupColour(int group) { return toRgb(cat::scarColour(group + 1)); }

}  // namespace lithoscan::ui
