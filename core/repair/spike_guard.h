// A guard for holes with a spike: an existing face that points into the hole with a sharp tip
// (the border turns back on itself there, by less than 20 degrees). Around such a tip the
// patch's faces can come to lie over the spike (docs/repair.md, Fig. 12), and the couple
// curves (couple_curve.h, beyond the seed paper's section V) make that likelier than the
// paper's straight segments: such holes are filled along the paper's segments. (Checking the
// patch and filling again only where it overlaps gave the same pairs at twice the time.)
#pragma once

#include "mesh/indexed_mesh.h"
#include "repair/hole_detection.h"
#include "repair/hole_patch.h"

namespace lithoscan {

// Whether the border turns back on itself somewhere: the angle between a border vertex's two
// border edges is below `degrees`.
bool holeHasSpike(const IndexedMesh& mesh, const Hole& hole, float degrees = 20.f);

// fillHole, along straight segments for holes with a spike.
HolePatch fillHoleGuarded(const IndexedMesh& mesh, const VertexFaces& around, const Hole& hole,
                          const HolePatchOptions& options);

}  // namespace lithoscan
