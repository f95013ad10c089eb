// The new points of a hole put into its patch: step (6) of the seed paper's hole filling
// (section V) without the reconstruction's rings and assembly. The hole's border is closed
// first by loop triangulation (mesh/loop_triangulation.h: the minimum-area patch of proper
// faces); each new point then goes into the patch face it lies over (or, near an edge between
// two patch faces, into that edge), and Lawson flips restricted to the patch make it Delaunay
// again about the point (an edge goes to the other diagonal of its two faces when their
// opposite angles sum to more than pi). This is the refinement of Liepa (2003) and CGAL's
// triangulate_refine, with the points from the couples (vertex_coupling.h) instead of
// centroids.
//
// Three named steps, free functions over one small face set:
//   locatePoint       the patch face a point lies over (its projection inside the face): a
//                     walk across edges from a starting face, towards the most negative
//                     barycentric coordinate; the nearest face where the walk leaves the patch
//   insertPoint       a split of that face, or of the patch edge the point lies next to
//   delaunayFlips     Lawson flips of the patch's inner edges from a stack of edges
// Only faces from `regionStart` on are changed (the patch); the faces before them (the mesh's
// faces about the hole) are only read, and their edges are never flipped. Splits and flips
// keep the faces' orientation, emit no face below `minShape` (properFace) and fold no face
// onto its neighbour.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"

namespace lithoscan::repair {

struct PatchInsertionOptions {
    double minShape = 1e-3;  // as LoopTriangulationOptions::minShape: no thinner face is made
    // A point whose barycentric coordinate opposite an inner patch edge is below this splits
    // that edge (four faces) instead of its face (three, one of them thin).
    double edgeSplitBelow = 0.2;
    // A point nearer than this (mm) to the line of an edge of the patch's
    // border is left out: its face there would be a sliver (hole filling: a quarter of the
    // border's mean edge; the sphere rule keeps points half an edge from the border's
    // vertices, not from the middle of its edges).
    double minBorderGap = 0;
    // A flip may bend the two faces against each other by no more than this cosine, or than
    // they were bent before, whichever is more: on a curved patch the other diagonal is a
    // different surface, and Delaunay angles alone would take a crease for a better edge.
    double minFlipCos = 0.7;
    // Whether the patch is a plane triangulation in `plane` (every face counter-clockwise):
    // then points are located, and splits and flips checked, there, so no face folds. Else
    // in space, each new face facing within 90 degrees of the face it replaces.
    bool inPlane = true;
    // Cell size (mm) of the grid over `plane` that gives each walk a start near its point,
    // a face made lately in the point's cell (0: the last point's face).
    double cell = 0;
    // Flip the patch as it is to Delaunay before the first point (a fresh closing); false when
    // it is Delaunay already (points added to a patch this function made).
    bool flipFirst = true;
};

struct PatchInsertionReport {
    std::size_t inserted = 0;
    std::size_t skipped = 0;  // over no face that a split keeps proper and unfolded: left out
    std::size_t flips = 0;
};

// Inserts `insert` (indices into `points`, in that order) into the faces from `regionStart`
// on, with flips after each, after first flipping the patch as it is to Delaunay. The points
// that could not be put in are in no face afterwards. `plane`: the points projected onto the
// hole's plane (see inPlane and cell).
PatchInsertionReport insertIntoPatch(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector2f> plane,
                                     std::vector<Triangle>& faces, std::size_t regionStart,
                                     std::span<const std::uint32_t> insert, const PatchInsertionOptions& options = {});

}  // namespace lithoscan::repair
