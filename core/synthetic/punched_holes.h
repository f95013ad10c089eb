// Test meshes for hole filling (issue 17): holes of varied size with ragged borders punched
// into a closed mesh, and a re-triangulation that makes a synthetic tool look like a mesh made
// elsewhere (uneven triangles, collinear runs of vertices along edges that were split).
//
// punchHoles grows each hole from a random seed face by Eden growth (a random face of the
// front is taken at each step), with a share of steps that take the newest face of the front
// instead: tendrils, so borders zigzag and run in and out as a scan's or another program's
// holes do. Holes keep a ring of faces apart, and each is checked to be a disc whose border
// is one simple loop (faces that would leave a notch of one face are taken too; a hole that is
// still not a disc is dropped and another seed tried). Deterministic for a seed.
//
// makeIrregular collapses random edges (long edges beside short ones), splits random edges at their midpoints (both faces in two: the new vertex lies
// on the old edge, so the faces about it have collinear edges) and flips random edges whose two
// faces are nearly coplanar, when the flip leaves no sliver. The surface is not moved.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mesh/indexed_mesh.h"

namespace lithoscan::synth {

struct PunchOptions {
    std::size_t holes = 100;     // holes to punch (fewer when the mesh has no room)
    std::uint64_t seed = 1;
    std::size_t minFaces = 2;    // faces per hole, drawn log-uniformly in [minFaces, maxFaces]
    std::size_t maxFaces = 150;
    double tendrils = 0.35;      // share of growth steps that extend the newest face (ragged borders)
    // Seed faces whose normal is within this many degrees of +-z only (0: anywhere). 60 keeps
    // holes off a thin tool's margin, where a hole would cut through the blade.
    double maxSeedTiltDegrees = 0;
};

struct PunchedMesh {
    IndexedMesh mesh;                     // without the holes' faces and their inner vertices
    std::vector<std::size_t> holeFaces;   // faces removed per hole
};

// `closed`: a closed, consistently oriented 2-manifold (a synthetic tool's mesh).
PunchedMesh punchHoles(const IndexedMesh& closed, const PunchOptions& options = {});

struct IrregularOptions {
    std::uint64_t seed = 1;
    // Rounds of random half-edge collapses (one vertex of an edge moves onto the other where the
    // surface keeps its shape: no face turned, none sharper than minCollapseAngleDegrees), each
    // removing up to this share of the vertices: long edges beside short ones.
    int collapseRounds = 2;
    double collapseShare = 0.12;
    double minCollapseAngleDegrees = 8.0;
    double maxCollapseNormalTurnDegrees = 12.0;  // a moved face's normal turns by at most this
    double splitShare = 0.25;   // share of edges split at their midpoint
    double flipShare = 0.3;     // share of edges then tried for a flip
    double maxFlipDihedralDegrees = 8.0;  // flip only where the two faces are nearly coplanar
    double minFlipAngleDegrees = 12.0;    // and every angle of the two new faces is at least this
};

// A closed mesh re-triangulated unevenly; positions of the existing vertices unchanged.
IndexedMesh makeIrregular(const IndexedMesh& closed, const IrregularOptions& options = {});

}  // namespace lithoscan::synth
