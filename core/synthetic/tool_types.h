// The kinds of artifact the synthetic generator makes, their command-line names and the ranges
// of size and edge angle each kind is drawn from. The kinds follow the objects of the seed paper
// (arrow head Fig. 7, chopper Fig. 8, pot fragment Fig. 9, knife Fig. 10-11, scraper Fig. 12)
// plus the hand axe, the common large biface of lithic collections.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace lithoscan::synth {

enum class ToolType {
    Arrowhead,    // thin bifacial point
    Knife,        // stone knife or blade: long, narrow, dorsal ridge, flat ventral face
    Scraper,      // end scraper: unifacial, steep retouch at the distal end
    Chopper,      // pebble tool: mostly cortex, a few large scars at one end
    Handaxe,      // teardrop biface with large scars on both faces
    PotFragment,  // curved sherd with rounded breaks, no sharp edge and no scar
};

// Every kind, in the order above.
std::span<const ToolType> allToolTypes() noexcept;

// "arrowhead", "knife", "scraper", "chopper", "handaxe", "pot-fragment".
const char* toolTypeName(ToolType type) noexcept;
// The kind with that name (case-insensitive; "blade" is accepted for knife and "pot" for
// pot-fragment), or nothing.
std::optional<ToolType> parseToolType(std::string_view name) noexcept;
// "arrowhead, knife, ...": for help texts and error messages.
std::string toolTypeList();

struct ToolTypeTraits {
    double minLength;       // mm, the natural range a random length is drawn from
    double maxLength;       // mm
    double minEdgeAngle;    // degrees, range of the working edge (see StoneTool::margin)
    double maxEdgeAngle;    // degrees
    bool hasSharpEdges;     // false for the pot fragment: its whole rim is rounded
    bool bifacial;          // scars on both faces by design
};

const ToolTypeTraits& toolTypeTraits(ToolType type) noexcept;

// Every tool may be asked for at any length in this range (the board shrinks tools to fit).
inline constexpr double kMinToolLength = 15.0;   // mm
inline constexpr double kMaxToolLength = 150.0;  // mm

}  // namespace lithoscan::synth
