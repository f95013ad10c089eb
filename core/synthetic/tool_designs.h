// The six kinds of synthetic artifact as heightfield designs (heightfield_tool.h): outline,
// thickness, edge angles and the sequence of flake removals of each kind, drawn from a seed.
// The parameters follow the usual descriptions of lithic analysis (Inizan et al., "Technology
// and Terminology of Knapped Stone", 1999): bifacial pressure-flaked points, blades with a
// dorsal ridge left by two earlier blade removals and a flat ventral face, end scrapers with
// abrupt distal retouch, choppers as pebbles with a few large removals at one end, hand axes
// with invasive bifacial removals, and pot sherds with rounded breaks.
#pragma once

#include <cstdint>

#include "synthetic/heightfield_tool.h"
#include "synthetic/tool_types.h"

namespace lithoscan::synth {

// The design of one tool of `type`, `length` mm long (its extent along x), from `seed`. The
// edge angles of the working edge fall inside toolTypeTraits(type) by construction: each
// face's margin slope is chosen for the upper end of the range, and every scar keeps enough of
// the thickness (ScarBowl::depth) to stay above the lower end.
HeightfieldDesign designTool(ToolType type, std::uint64_t seed, double length);

}  // namespace lithoscan::synth
