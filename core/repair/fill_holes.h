// Hole filling of a reconstructed artifact: the seed paper's vertex-coupling method (section V,
// Fig. 6, Table 2) extended to the holes real scans leave (non-convex, long and thin, not
// planar, next to sharp edges), with optional fairing.
//
//   (1) holes from boundary edges (hole_detection.h); a size limit leaves larger openings
//       (an unscanned underside) alone
//   (2)-(5) initial point, vertex couples, candidate points, sphere rule (vertex_coupling.h)
//   (6) the border closed by loop triangulation and the new points put in by splits and
//       Delaunay flips, repeated until the hole is closed (hole_patch.h, patch_insertion.h)
//   then Laplacian smoothing of the new points with the border fixed, and optionally fairing
//   (smoothing.h).
// Holes are filled in parallel; the result does not depend on the number of threads.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "base/progress.h"
#include "mesh/indexed_mesh.h"
#include "repair/hole_patch.h"

namespace lithoscan::repair {

struct HoleFillingOptions {
    // Holes with more border edges than this are left open (0: no limit). A scan's unscanned
    // underside is one big hole; a limit keeps it open when the user wants it so.
    std::size_t maxHoleEdges = 0;
    double maxHoleDiameter = 0;  // mm; holes wider than this are left open (0: no limit)
    int smoothingIterations = 3;  // Laplacian steps on the new points, border fixed (the paper)
    bool fair = false;            // bi-Laplacian fairing: the patch meets its surroundings smoothly
    HolePatchOptions patch;       // the machinery (its smoothing fields are set from the above)
};

struct HoleFillingReport {
    std::size_t holesFound = 0, holesFilled = 0;
    std::size_t holesTooLarge = 0;  // left open by the size limit
    std::size_t holesLeftOpen = 0;  // within the limit but not closed completely
    // Border loops left open because one lies inside the other: a hole with an island of
    // faces in it (the hole's outer border and the island's border, both counted). Filling
    // each loop on its own would lay two patches over each other.
    std::size_t nestedLoops = 0;
    // Border loops left open because they run side by side with another loop all along, a
    // few edge lengths apart: the two borders of one band of missing surface (a gap along a
    // thin blade's margin between its upper and lower face: hole_band.h). Filling each loop
    // on its own would lay a cap across the whole tool.
    std::size_t bandLoops = 0;
    std::size_t newPoints = 0, newTriangles = 0;
    double seconds = 0;
    // Of holesLeftOpen: holes given up after a round whose open border grew to several times
    // the hole's (HolePatchOptions::maxOpenGrowth). They are left as they were, with no patch.
    std::size_t holesGivenUp = 0;
    // Every hole within the limit that is still open, and why.
    struct OpenHole {
        std::size_t edges = 0;
        double perimeter = 0, diameter = 0;  // mm
        std::size_t rounds = 0;
        std::size_t openLoops = 0, openEdges = 0;  // given up: what the rounds had left open
        bool gaveUp = false;
        std::string reason;
    };
    std::vector<OpenHole> leftOpen;
};

// Fills the holes of a mesh whose faces are consistently oriented (as reconstruction makes
// them). New vertices are appended after the existing ones, new faces after the existing
// faces; existing vertices, faces and labels are not changed. A hole with an island inside is
// left open (nestedLoops), and so are two loops that run side by side all along, the borders
// of one band (bandLoops). New faces are labelled
// kLabelFilled (a mesh without labels gets them, kLabelNone for its own faces). New vertices
// get normals from their faces when the mesh has a normal channel. Throws Cancelled when the
// progress' stop token asks for it (the mesh is then unchanged).
HoleFillingReport fillHoles(IndexedMesh& mesh, const HoleFillingOptions& options = {}, const Progress& progress = {});

}  // namespace lithoscan::repair
