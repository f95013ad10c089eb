// The k nearest neighbours of every point of a scan, through a uniform grid: step (1) of
// Gopi's method (seed paper section II) for a whole cloud at once.
//
// Why beside nanoflann's k-d tree (KnnIndex): the tree answers each query from its root, about
// 1.1 us a point at k = 12 on this project's machine, and building it takes a thread 0.2 s for
// a million points; together 0.8 s of the 2 s that issue 3 allows a million-point
// reconstruction. A scan's samples lie on a surface at a nearly even spacing, so cells about as
// wide as the distance to the k-th neighbour hold each point's neighbours in the 27 cells
// around its own, and the points of one cell share the search: the cells' points are sorted
// by cell, so the 27 cells are 9 runs of memory.
//
// A row is kept only where it is proven exact: its k-th neighbour is nearer than any point
// outside the 27 cells can be. Points where that fails (sparse margins, strays) are returned
// for the k-d tree, so the table is the one the tree would give, up to the order of neighbours
// at exactly equal distances (here: by index).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "base/progress.h"
#include "geometry/knn_index.h"

namespace lithoscan {

// Fills the rows of `table` (its k set, its arrays sized for every point) of the points whose
// neighbours the grid proves; returns the other points' indices, ascending, for the caller to
// search otherwise. The point itself is left out of its row; duplicates of it are not.
// Distances are summed as nanoflann sums them, so they are the same floats.
// Fastest when the points come in a spatial order (mortonOrder): the cell size is estimated
// from runs of neighbouring indices. Any order gives the same table.
std::vector<std::uint32_t> gridAllNeighbors(std::span<const Eigen::Vector3f> points, NeighborTable& table,
                                            const Progress& progress = {});

}  // namespace lithoscan
