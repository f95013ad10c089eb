// Step (6) of the seed paper's hole filling (section V) and its repetition: the new points of
// a hole (vertex_coupling.h) and its border are triangulated by the reconstruction's own
// machinery (Gopi's local Delaunay rings, local_delaunay.h, and the triangle assembly,
// triangle_assembly.h), "repeatedly until all holes on the surface are filled", and the new
// points are smoothed with the border fixed (smoothing.h).
//
// How the reconstruction is put to work on a hole: the faces around the hole (the ring of
// faces at its border vertices) go into the assembly first as fixed faces, so the patch's
// triangles must fit against them exactly as reconstruction's triangles fit against each other
// (each edge at most two faces, no overlapping sectors about a vertex).
// Then the rings of the border and new points propose the patch. The frames are the
// surface's own normals: area-weighted face normals at the border, and for a new point those
// of the nearest border vertices, so a border that is not planar (a hole over a ridge or next
// to a sharp margin) is triangulated in the tangent planes of its own parts. What the rings
// leave open (a gap of a non-convex or long thin hole, where couples cross outside or run
// along the hole) is a smaller hole of the next round: coupled, triangulated and closed the
// same way, the smallest without new points by loop triangulation (mesh/loop_triangulation.h:
// the minimum-area patch of proper faces), or where no such patch fits (a loop round a thin
// margin whose vertices are joined by edges elsewhere) by a fan to a new point at its centre,
// after taking out the patch faces beside it. No face without area against its edges is ever
// emitted (HolePatchOptions::minFaceShape).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"
#include "repair/hole_detection.h"
#include "repair/vertex_coupling.h"

namespace lithoscan {

struct HolePatchOptions {
    CouplingOptions coupling;
    std::size_t closeGapsUpTo = 12;  // gaps of at most this many edges: loop triangulation after each round
    int maxRounds = 8;               // rounds of coupling and triangulation of what is left open
    std::size_t finalCloseUpTo = 400;  // after the rounds: minimum-area closing of gaps up to this
    // A hole's border longer than this is cut by chords into pieces of at most this many edges
    // before its minimum-area closing (whose cost grows with the cube of the length).
    std::size_t closePieceUpTo = 64;
    // No face is emitted whose twice area is below this times its longest edge squared (the
    // rings' proposals and the closing alike: mesh/loop_triangulation.h).
    double minFaceShape = 1e-3;
    // Fail fast: when after a round the border still open has more edges than this times the
    // hole's own, the hole is given up (left as it was, no patch; 0: never).
    double maxOpenGrowth = 3.0;
    int smoothingIterations = 3;     // Laplacian steps on the new points, border fixed (paper)
    bool fair = false;               // bi-Laplacian fairing against the surroundings (beyond the paper)
    // The fairing's pull back towards the smoothed patch (smoothing.h): it fairs away what
    // departs from the couple curves' surface over less than about 20 spacings and keeps the
    // longer shape the curves follow (a pot's rounded break, which the bi-Laplacian alone
    // flattens: Fig. 9 0.198 -> 0.142 mm, one spacing 0.146).
    double fairScreening = 0.01;
    bool keepCreases = true;         // carry a sharp edge across the hole (hole_crease.h)
};

// Faces refer to mesh vertices by their index, and to new points as kNewVertex | i.
inline constexpr std::uint32_t kNewVertex = 0x80000000u;

struct HolePatch {
    std::vector<Eigen::Vector3f> newPoints;
    std::vector<Triangle> faces;  // oriented like the surroundings
    std::size_t rounds = 0;       // rounds of coupling and triangulation
    std::size_t leftOpen = 0;     // border loops still open inside the patch
    std::size_t creases = 0;      // sharp edges carried across the hole
    // Given up (maxOpenGrowth): no points, no faces; the hole stays as it was.
    bool gaveUp = false;
    std::size_t openEdgesAtGiveUp = 0, openLoopsAtGiveUp = 0;
    bool closed() const noexcept { return leftOpen == 0; }
};

// Fills one hole of `mesh` (consistently oriented; `around` its faces per vertex). Reads the
// mesh only, so holes can be filled in parallel.
HolePatch fillHole(const IndexedMesh& mesh, const VertexFaces& around, const Hole& hole,
                   const HolePatchOptions& options = {});

}  // namespace lithoscan
