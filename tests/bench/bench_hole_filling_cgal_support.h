// CGAL's hole filling for the benchmark (benchmark-only, behind LITHOSCAN_BENCH_CGAL): the
// mesh is copied into a CGAL Surface_mesh, each border cycle with at most maxEdges edges is
// filled by Polygon_mesh_processing::triangulate_refine_and_fair_hole (Liepa 2003: minimum
// weight triangulation, refinement, fairing), and the result is copied back with the new faces
// labelled kLabelFilled. Timed: the boundary cycles' extraction and the filling (not the copies).
#pragma once

#include <cstddef>

#include "mesh/indexed_mesh.h"

namespace lithoscan::bench {

struct CgalFillFigures {
    double seconds = 0;  // extract_boundary_cycles and the triangulate_refine_and_fair_hole calls
    std::size_t holes = 0, filled = 0, faired = 0, newPoints = 0, newTriangles = 0;
};

IndexedMesh cgalFillHoles(const IndexedMesh& mesh, std::size_t maxEdges, CgalFillFigures& figures);

}  // namespace lithoscan::bench
