// The four laser heads of the gantry (seed paper section III, Fig. 1): A and B look down from
// above at opposite tilts, C and D look up through the glass board at opposite tilts.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include <Eigen/Core>

namespace lithoscan {

enum class Head : std::uint8_t { A = 0, B = 1, C = 2, D = 3, Unknown = 255 };

constexpr int kHeadCount = 4;

char headLetter(Head h) noexcept;                       // 'A'..'D', '?' for Unknown
std::optional<Head> headFromLetter(char c) noexcept;    // case-insensitive
Head headFromIndex(int i) noexcept;                     // 0..3, anything else is Unknown

// Nominal tilt of each head's viewing axis from the board normal, about the board's y axis.
constexpr double kHeadTiltDegrees = 30.0;

// Unit vector from a measured surface point towards the head (the direction the head looks
// from), in board coordinates: z up, glass at z = 0. Normals of points a head measured point
// into this half-space, which is what orients them (core/geometry/normals.h).
Eigen::Vector3f headViewDirection(Head h) noexcept;

}  // namespace lithoscan
