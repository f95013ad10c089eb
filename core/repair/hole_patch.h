// Step (6) of the seed paper's hole filling (section V) and its repetition: the new points of
// a hole (vertex_coupling.h) and its border are triangulated "repeatedly until all holes on
// the surface are filled", and the new points are smoothed with the border fixed
// (smoothing.h).
//
// Each round, per loop: the couples' points (steps (2)-(5)); the loop closed by loop
// triangulation (mesh/loop_triangulation.h: the minimum-area patch of proper faces), held to
// the plane of the surface's mean normal along it where the loop is simple there (only faces
// that turn the loop's way: a plane triangulation, so the points go in without folds), a loop
// longer than closePieceUpTo cut by chords first; then the points put into that closing by
// face and edge splits with Lawson flips restricted to it (patch_insertion.h). The faces about
// the hole that a patch face could pass under (steep or folded in the plane, a spike's tip)
// are obstacles (patch_obstacles.h): a planar closing that cuts one is closed again in space,
// and patch faces that cut one are replaced by a closing that tests every obstacle. What stays
// open (a loop no patch of proper faces closes; across a sharp edge the crease's other side) is
// the next round's; where no patch without new points fits (a loop round a thin margin whose
// vertices are joined by edges elsewhere) a fan to a new point at its centre, after taking out
// the patch faces beside it. No face without area against its edges is ever emitted
// (HolePatchOptions::minFaceShape). Until issue 17 the reconstruction's rings and triangle
// assembly (with fixed faces and an obstacle hook) made the patch; repair no longer uses them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"
#include "repair/hole_detection.h"
#include "repair/vertex_coupling.h"

namespace lithoscan::repair {

struct HolePatchOptions {
    CouplingOptions coupling;
    std::size_t closeGapsUpTo = 12;  // gaps of at most this many edges: loop triangulation after each round
    int maxRounds = 8;               // rounds of coupling and triangulation of what is left open
    std::size_t finalCloseUpTo = 400;  // after the rounds: minimum-area closing of gaps up to this
    // A hole's border longer than this is cut by chords into pieces of at most this many edges
    // before its minimum-area closing (whose cost grows with the cube of the length).
    std::size_t closePieceUpTo = 64;
    // No face is emitted whose twice area is below this times its longest edge squared (the
    // closing, the splits and the flips alike: mesh/loop_triangulation.h).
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

}  // namespace lithoscan::repair
