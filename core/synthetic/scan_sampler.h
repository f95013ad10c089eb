// A simulated scan of a mesh: a locally uniform (blue-noise) point cloud at a given spacing,
// with gaussian noise along the surface normal and dropouts, and per point the face it came
// from, so that its ground-truth normal and scar label are known.
//
// Sampling is dart throwing in the manner of Cline, Jeschke, White, Razdan and Wonka, "Dart
// Throwing on Surfaces" (EGSR 2009): random candidates, oversampled in proportion to area, are
// visited in random order and kept when no kept point lies within the Poisson radius (3D
// Euclidean, through a hash grid). That gives what the reconstruction (Gopi, Krishnan, Silva,
// "Surface reconstruction based on lower dimensional localized Delaunay triangulation", 2000)
// assumes: no two points closer than the radius, no gap much wider.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/point_cloud.h"
#include "mesh/indexed_mesh.h"

namespace lithoscan::synth {

struct SampleOptions {
    double spacing = 0.2;        // mm: the mean distance from a point to its nearest neighbour
    double noise = 0.0;          // mm: standard deviation of gaussian noise along the normal
    double dropout = 0.0;        // fraction of the points lost, in [0, 1)
    double dropoutRadius = 0.0;  // mm: 0 loses points one by one; > 0 in round patches (holes)
    std::uint64_t seed = 1;
    double oversampling = 8.0;   // candidates per kept point; more is closer to maximal
};

struct SampledCloud {
    PointCloud cloud;                       // positions (noisy) and ground-truth normals
    std::vector<std::uint32_t> sourceFace;  // face of the mesh each point was drawn from
    std::size_t droppedPoints = 0;          // how many the dropout removed
};

// The mean nearest-neighbour distance over the Poisson radius that dart throwing gives at the
// default oversampling (measured; sampleScan uses it to hit the requested spacing).
inline constexpr double kSpacingOverRadius = 1.11;

// Samples the faces of `mesh` (its face normals give the noise direction and the output
// normals). Deterministic for a given seed. Throws InvalidArgument for a non-positive spacing,
// negative noise, a dropout outside [0, 1) or an empty mesh.
SampledCloud sampleScan(const IndexedMesh& mesh, const SampleOptions& options = {});

}  // namespace lithoscan::synth
