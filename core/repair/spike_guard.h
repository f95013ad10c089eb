// A guard for holes with a spike: an existing face that points into the hole with a sharp tip
// (the border turns back on itself there, by less than 30 degrees). Around such a tip the
// patch's faces can come to lie over the spike (docs/repair.md, Fig. 12), and the couple
// curves (couple_curve.h, beyond the seed paper's section V) make that likelier than the
// paper's straight segments. For such holes the patch is checked for faces that cut the
// spike or each other, and where it has any, the hole is filled again along straight
// segments and the patch with fewer intersecting pairs is kept.
#pragma once

#include <cstddef>

#include "mesh/indexed_mesh.h"
#include "repair/hole_detection.h"
#include "repair/hole_patch.h"

namespace lithoscan {

// Whether the border turns back on itself somewhere: the angle between a border vertex's two
// border edges is below `degrees`.
bool holeHasSpike(const IndexedMesh& mesh, const Hole& hole, float degrees = 30.f);

// Pairs of faces that intersect, of which one is the patch's, among the patch and the faces
// around the hole's border vertices.
std::size_t patchIntersections(const IndexedMesh& mesh, const VertexFaces& around, const Hole& hole,
                               const HolePatch& patch);

// fillHole, with the guard above for holes with a spike.
HolePatch fillHoleGuarded(const IndexedMesh& mesh, const VertexFaces& around, const Hole& hole,
                          const HolePatchOptions& options);

}  // namespace lithoscan
