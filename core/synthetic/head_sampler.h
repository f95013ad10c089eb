// A quick stand-in for the gantry's four heads (seed paper section III, Fig. 1), for tests and
// benchmarks of the processing stages that need many artifacts fast: every head samples the
// faces it looks at (face normal within `maxViewAngle` of the head's view direction,
// core/geometry/head.h) independently with the scan sampler's blue noise, with its own seed, and
// then carries a small deliberate rigid error (what is left after calibration). Occlusion is
// not modelled (the simulator, app/gantry-sim, does that); so every head sees the concave parts
// its faces point at.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "geometry/point_cloud.h"
#include "mesh/indexed_mesh.h"

namespace lithoscan::synth {

struct HeadSampleOptions {
    double spacing = 0.3;          // mm, each head's mean nearest-neighbour distance
    double noise = 0.02;           // mm along the normal
    double maxViewAngle = 80.0;    // degrees between a face's normal and the head's view direction
    std::uint64_t seed = 1;
    // Per head A..D: a translation (mm) and a rotation vector (rad, about the points' centroid).
    std::array<Eigen::Vector3d, 4> offset{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                          Eigen::Vector3d::Zero()};
    std::array<Eigen::Vector3d, 4> rotation{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                            Eigen::Vector3d::Zero()};
    std::uint8_t headMask = 0x0F;
};

// Points of all heads (head ids set, no normals: heads measure positions only), head A's
// first, then B, C, D. Deterministic for given options.
PointCloud sampleHeads(const IndexedMesh& mesh, const HeadSampleOptions& options = {});

}  // namespace lithoscan::synth
