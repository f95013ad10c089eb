// Holes bounded by two border loops that run side by side (beyond the seed paper, whose holes
// each have one border): a gap along a thin blade's margin that the reconstruction left
// between the upper and the lower face, so that each face is a sheet with one border loop
// running round the whole tool, the two loops a fraction of a millimetre apart. The missing
// surface is the band between the loops, not the inside of either loop: filled loop by loop,
// as discs, each loop got a cap across the whole tool, through the blade and over the other
// sheet (on the board pipeline's small knife: 8,000 new points, p95 0.48 mm from the truth).
// Such loops are found here so that they are left open and counted, as a hole with an island
// is (fill_holes.h); stitching the band is not done yet (docs/repair.md).
#pragma once

#include <span>

#include <Eigen/Core>

namespace lithoscan::repair {

struct BandOptions {
    // Two loops are the borders of one band when every vertex of each lies within this many
    // mean border edge lengths (the mean of the two loops' l) of the other loop...
    float maxWidth = 4.f;
    // ...and each loop is at least this many band widths across (two small holes near each
    // other are no band). The board pipeline's knife: 37 (45 mm across, 1.2 mm wide); two
    // punched holes facing each other across a coarse knife's blade (2.5 mm edges): 4.4-5.4,
    // which 4 took for bands.
    float minLengthOverWidth = 10.f;
};

// Do two loops (positions in loop order) run side by side all along? `la`, `lb`: their mean
// edge lengths; `diameterA`, `diameterB`: their diameters.
bool runSideBySide(std::span<const Eigen::Vector3f> a, std::span<const Eigen::Vector3f> b, float la, float lb, double diameterA,
                   double diameterB, const BandOptions& options = {});

}  // namespace lithoscan::repair
