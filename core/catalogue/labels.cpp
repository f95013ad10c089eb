// Label classes and their colours (labels.h).
#include "catalogue/labels.h"

#include <algorithm>
#include <array>
#include <set>

namespace lithoscan::cat {
namespace {

struct ClassInfo {
    LabelClass cls;
    std::string_view key, title;
    std::uint32_t colour;
};

constexpr std::array<ClassInfo, 9> kClasses{{
    {LabelClass::None, "none", "Not labelled", 0xc8c8c8},
    {LabelClass::FlakeScar, "flake_scar", "Flake scar", 0x1f77b4},
    {LabelClass::Ridge, "ridge", "Ridge", 0x202020},
    {LabelClass::Cortex, "cortex", "Cortex", 0xc49c5e},
    {LabelClass::Retouch, "retouch", "Retouch", 0xd62728},
    {LabelClass::Percussion, "percussion", "Point of percussion / bulb", 0xff7f0e},
    {LabelClass::Break, "break", "Break", 0x9467bd},
    {LabelClass::Other, "other", "Other", 0x7f7f7f},
    {LabelClass::Filled, "filled", "Filled hole", 0xe377c2},
}};

// Tableau-like qualitative palette without the greys and the class colours above, so that
// neighbouring scar numbers stand apart.
constexpr std::array<std::uint32_t, 12> kScarPalette{0x4e79a7, 0xf28e2b, 0x59a14f, 0xedc948, 0xb07aa1, 0x76b7b2,
                                                     0xff9da7, 0x9c755f, 0x86bcb6, 0xe15759, 0x499894, 0xd4a6c8};

const ClassInfo& info(LabelClass c) noexcept {
    for (const auto& i : kClasses)
        if (i.cls == c) return i;
    return kClasses[0];
}

}  // namespace

std::string_view labelClassKey(LabelClass c) noexcept { return info(c).key; }
std::string_view labelClassTitle(LabelClass c) noexcept { return info(c).title; }
std::uint32_t labelClassColour(LabelClass c) noexcept { return info(c).colour; }

std::optional<LabelClass> labelClassFromKey(std::string_view key) noexcept {
    for (const auto& i : kClasses)
        if (i.key == key) return i.cls;
    return std::nullopt;
}

std::uint32_t scarColour(int scarNumber) noexcept {
    if (scarNumber <= 0) return labelClassColour(LabelClass::FlakeScar);
    return kScarPalette[static_cast<std::size_t>(scarNumber - 1) % kScarPalette.size()];
}

const LabelDef* findLabel(const Legend& legend, std::int32_t value) noexcept {
    for (const auto& d : legend)
        if (d.value == value) return &d;
    return nullptr;
}

std::uint32_t labelColour(const Legend& legend, std::int32_t value) noexcept {
    if (const LabelDef* d = findLabel(legend, value)) return d->colour;
    if (value == 0) return labelClassColour(LabelClass::None);
    if (value < 0) return labelClassColour(LabelClass::Filled);
    return scarColour(value);
}

Legend defaultLegend(const std::vector<std::int32_t>& faceLabels) {
    const std::set<std::int32_t> values(faceLabels.begin(), faceLabels.end());
    Legend legend;
    for (std::int32_t v : values) {
        LabelDef d;
        d.value = v;
        if (v == 0) {
            d.cls = LabelClass::None;
        } else if (v < 0) {
            d.cls = LabelClass::Filled;
        } else {
            d.cls = LabelClass::FlakeScar;
            d.scarNumber = v;
            d.name = "scar " + std::to_string(v);
        }
        d.colour = labelColour({}, v);
        legend.push_back(std::move(d));
    }
    return legend;
}

}  // namespace lithoscan::cat
