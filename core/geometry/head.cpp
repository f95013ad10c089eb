#include "geometry/head.h"

#include <cmath>
#include <numbers>

namespace lithoscan {

char headLetter(Head h) noexcept {
    switch (h) {
        case Head::A: return 'A';
        case Head::B: return 'B';
        case Head::C: return 'C';
        case Head::D: return 'D';
        default: return '?';
    }
}

std::optional<Head> headFromLetter(char c) noexcept {
    switch (c) {
        case 'A': case 'a': return Head::A;
        case 'B': case 'b': return Head::B;
        case 'C': case 'c': return Head::C;
        case 'D': case 'd': return Head::D;
        default: return std::nullopt;
    }
}

Head headFromIndex(int i) noexcept { return (i >= 0 && i < kHeadCount) ? static_cast<Head>(i) : Head::Unknown; }

Eigen::Vector3f headViewDirection(Head h) noexcept {
    const float t = static_cast<float>(kHeadTiltDegrees * std::numbers::pi / 180.0);
    const float s = std::sin(t), c = std::cos(t);
    switch (h) {
        case Head::A: return {s, 0.f, c};     // above, tilted towards +x
        case Head::B: return {-s, 0.f, c};    // above, tilted towards -x
        case Head::C: return {s, 0.f, -c};    // below the glass, tilted towards +x
        case Head::D: return {-s, 0.f, -c};   // below the glass, tilted towards -x
        default: return {0.f, 0.f, 0.f};
    }
}

}  // namespace lithoscan
