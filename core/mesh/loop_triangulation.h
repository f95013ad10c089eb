// Loop triangulation: the minimum-area closing of a small boundary loop, by dynamic programming
// over the loop's vertices (Barequet and Sharir 1995; the closing used by Liepa 2003 and CGAL's
// triangulate_hole). It is the last step of the seed paper's hole filling (section V: the holes
// are triangulated "repeatedly until all holes on the surface are filled"): what the rings of
// the new points leave open are small loops, closed here without new points. It needs no
// projection, so it also closes loops that wrap round a sharp margin.
//
// Two free functions, in two named steps:
//   triangulateLoop  one loop: the patch of least area among those whose faces are all proper
//                    triangles (a face whose area is below LoopTriangulationOptions::minShape
//                    against its longest edge is never chosen, so three collinear border
//                    vertices, e.g. along an edge another program split, never become a face),
//                    whose diagonals are no edges already, and, where any such patch exists,
//                    that neither folds back onto a face across a loop edge nor cuts an obstacle
//   closeLoops       the loops of an oriented face set: each loop turned to run against the
//                    faces beside it, triangulated, and its patch appended, so the faces stay
//                    consistently oriented and every edge keeps at most two faces
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"

namespace lithoscan {

struct LoopTriangulationOptions {
    // A face is degenerate, and never emitted, when twice its area is below minShape times its
    // longest edge squared (its height over its longest edge, over 0.87 for an equilateral
    // face). mesh_stats' degenerate test is 1e-9; this keeps a margin of six orders.
    double minShape = 1e-3;
    std::size_t maxEdges = 400;          // longer loops are left open
    // `cuts` is asked about the m - 2 faces of the patch chosen by area; only when one cuts, and
    // the loop has at most this many edges, the patch is chosen again with every candidate
    // face tested (m^3 / 6 of them).
    std::size_t obstacleResolveUpTo = 12;
    // When set, faces it refuses are never chosen (hole filling: faces that turn against the
    // loop in its plane, so that the patch is a plane triangulation there).
    std::function<bool(const Triangle&)> admissible;
};

// Whether a face of the patch cuts what must not be cut (hole filling: the faces about the
// hole, patch_obstacles.h). Such faces are taken only where nothing else closes the loop.
using LoopObstacleTest = std::function<bool(const Triangle&)>;
// Whether a diagonal a-b is an edge already (it would get a third face): forbidden.
using LoopEdgeTest = std::function<bool(std::uint32_t, std::uint32_t)>;
// Normal of the face across loop edge a -> b (zero when there is none), for the fold test.
using LoopNeighbourNormal = std::function<Eigen::Vector3f(std::uint32_t, std::uint32_t)>;

struct LoopPatch {
    std::vector<Triangle> faces;  // loop.size() - 2, running the loop's direction
    bool closed = false;          // false: no patch of proper faces exists
    bool penalized = false;       // closed only with a fold or a face that cuts an obstacle (a loop of
                                  // three, which has one patch, is not tested for obstacles)
};

// Step 1: one loop (vertex indices into `points`, in order; at least 3).
LoopPatch triangulateLoop(std::span<const Eigen::Vector3f> points, std::span<const std::uint32_t> loop,
                          const LoopEdgeTest& isEdge = {}, const LoopNeighbourNormal& neighbour = {},
                          const LoopObstacleTest& cuts = {}, const LoopTriangulationOptions& options = {});

struct LoopClosingReport {
    std::size_t closed = 0;
    std::size_t penalized = 0;  // of closed: with a fold or an obstacle cut (nothing else fitted)
    std::size_t tooLong = 0;    // more than maxEdges edges
    std::size_t notClosed = 0;  // no patch of proper faces, or none that fits the faces
    std::size_t faces = 0;      // appended
    std::vector<std::size_t> open;  // indices of the loops left open, ascending
};

// Step 2: closes `loops` (border loops of `faces`, which are consistently oriented; either
// direction) and appends their patches to `faces`. Loops are closed in order.
LoopClosingReport closeLoops(std::span<const Eigen::Vector3f> points, std::vector<Triangle>& faces,
                             std::span<const std::vector<std::uint32_t>> loops, const LoopObstacleTest& cuts = {},
                             const LoopTriangulationOptions& options = {});

// A loop that passes a vertex more than once (two fans meet there) as simple loops, each
// visiting a vertex once (pieces of fewer than 3 vertices included: an edge walked there and
// back).
std::vector<std::vector<std::uint32_t>> simpleLoops(std::span<const std::uint32_t> walk);

// Whether face t over `points` is a proper triangle for the options' minShape.
bool properFace(std::span<const Eigen::Vector3f> points, const Triangle& t, double minShape);

}  // namespace lithoscan
