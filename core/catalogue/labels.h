// Annotation labels of the catalogue (issue 14): a per-face int32 label, and a legend that says
// what each label value means. The classes are the lithic analyst's: a flake scar with its
// number and its order of removal, a ridge between scars, cortex, retouch, the point of
// percussion or the bulb, a break, and other. Label 0 is "not labelled"; -1 is a face that hole
// filling added (mesh/indexed_mesh.h), shown but never painted by the user.
// Qt-free, so that the exporters and the CLI use it without Qt.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lithoscan::cat {

enum class LabelClass { None, FlakeScar, Ridge, Cortex, Retouch, Percussion, Break, Other, Filled };

// "flake_scar", "ridge", "cortex", "retouch", "percussion", "break", "other", "none", "filled".
std::string_view labelClassKey(LabelClass c) noexcept;
// The English name for legends ("Flake scar", "Point of percussion / bulb", ...).
std::string_view labelClassTitle(LabelClass c) noexcept;
std::optional<LabelClass> labelClassFromKey(std::string_view key) noexcept;
// The default colour of a class, 0xRRGGBB (a scar's own colour comes from scarColour).
std::uint32_t labelClassColour(LabelClass c) noexcept;
// Distinct, stable colours for scar numbers 1, 2, 3, ... (a qualitative palette that repeats).
std::uint32_t scarColour(int scarNumber) noexcept;

// What one label value means.
struct LabelDef {
    std::int32_t value = 0;          // the per-face value
    LabelClass cls = LabelClass::None;
    int scarNumber = 0;              // flake scars: the analyst's number, 1..N; 0 otherwise
    int removalOrder = 0;            // flake scars: order of removal (1 = earliest), 0 = unknown
    std::uint32_t colour = 0;        // 0xRRGGBB
    std::string name;                // free text, e.g. "scar 3 (ventral)"
};

using Legend = std::vector<LabelDef>;

// The legend entry of a value, or nullptr.
const LabelDef* findLabel(const Legend& legend, std::int32_t value) noexcept;
// The colour of a face label: its legend entry's, else 0 -> light grey, -1 -> the "filled"
// colour, a positive value without an entry -> scarColour(value).
std::uint32_t labelColour(const Legend& legend, std::int32_t value) noexcept;
// A legend for labels as the synthetic tools and the pipeline carry them (0 none, -1 filled,
// 1..N flake scars numbered by their value).
Legend defaultLegend(const std::vector<std::int32_t>& faceLabels);

}  // namespace lithoscan::cat
