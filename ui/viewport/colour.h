// Colours of the viewport's data: an 8-bit RGB triple, the heads' colours (A red, B green,
// C blue, D yellow: the scan page shows where each head's points come from) and a face label's
// colour map for meshes (core's labels: 0 cortex, 1..N flake scars, -1 filled holes).
#pragma once

#include <cstdint>
#include <unordered_map>

namespace lithoscan {
enum class Head : std::uint8_t;  // core/geometry/head.h; declared here to keep Eigen out
}

namespace lithoscan::ui {

struct Rgb {
    std::uint8_t r = 0, g = 0, b = 0;
    friend bool operator==(const Rgb&, const Rgb&) = default;
};

// The colour a head's points are drawn in; Head::Unknown is grey.
Rgb headColour(Head head) noexcept;

// Face label -> colour; labels without an entry get `fallback`.
struct LabelColours {
    std::unordered_map<std::int32_t, Rgb> colours;
    Rgb fallback{190, 185, 175};

    Rgb operator()(std::int32_t label) const {
        auto it = colours.find(label);
        return it == colours.end() ? fallback : it->second;
    }
};

}  // namespace lithoscan::ui
