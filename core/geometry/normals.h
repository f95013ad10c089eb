// Normal estimation, step (2) of Gopi's method (seed paper section II): the normal at p is the
// direction that minimises the variance of its dot products with the vectors from p to its k
// nearest neighbours, i.e. the eigenvector of the smallest eigenvalue of the neighbourhood's
// covariance (PCA). Orientation: towards the head that measured the point when the head is
// known; otherwise propagated over the neighbourhood graph along a minimum spanning tree of
// the weights 1 - |n_i . n_j| (Hoppe et al., SIGGRAPH 1992), seeded at the highest point of
// each connected part with an upward normal, so a closed artifact gets outward normals.
#pragma once

#include <cstddef>

#include "base/progress.h"
#include "geometry/knn_index.h"
#include "geometry/point_cloud.h"

namespace lithoscan {

enum class NormalOrientation {
    Automatic,    // by head where every point's head is known, else by propagation
    ByHead,       // towards headViewDirection(head); points of unknown head by propagation
    Propagation,  // Hoppe's minimum spanning tree
    None,         // leave the PCA sign as it comes
};

struct NormalOptions {
    std::size_t k = 16;  // neighbours for the PCA; 10-20 suits 0.1-0.5 mm scans with light noise
    NormalOrientation orientation = NormalOrientation::Automatic;
};

// Writes unit normals into cloud (enabling the channel). Uses `neighbors` when given (k columns
// are taken from it, at most options.k), otherwise builds its own index.
void estimateNormals(PointCloud& cloud, const NormalOptions& options = {}, const Progress& progress = {});
void estimateNormals(PointCloud& cloud, const NeighborTable& neighbors, const NormalOptions& options = {},
                     const Progress& progress = {});

// Flips normals so that they agree along a minimum spanning tree of the neighbour graph
// (Hoppe's propagation); exposed for stages that already have normals of arbitrary sign.
void orientNormalsByPropagation(PointCloud& cloud, const NeighborTable& neighbors);

}  // namespace lithoscan
