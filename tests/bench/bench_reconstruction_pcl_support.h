// PCL's greedy projection triangulation (Marton, Rusu and Beetz, "On Fast Surface Reconstruction
// Methods for Large and Noisy Datasets", ICRA 2009) as the reference the reconstruction benchmark
// compares Lithoscan with, behind a small interface so that PCL's headers stay in one file.
// Only built with LITHOSCAN_BENCH_PCL: the product never links PCL.
#pragma once

#include <cstddef>
#include <memory>

#include "geometry/point_cloud.h"
#include "mesh/indexed_mesh.h"

namespace lithoscan::bench {

// The parameters issue 3 fixes for the comparison.
struct GreedyProjectionOptions {
    int normalK = 20;                // NormalEstimationOMP neighbours
    double mu = 2.5;                 // GP3's distance multiplier
    double radiusOverSpacing = 6.0;  // search radius = this times the cloud's mean spacing
    int maxNeighbours = 100;
    double maxSurfaceAngleDeg = 45, minAngleDeg = 10, maxAngleDeg = 120;
    bool normalConsistency = false;
};

class PclGreedyProjection {
public:
    // Converts the positions to PCL's point type (not part of the measured step).
    explicit PclGreedyProjection(const PointCloud& cloud);
    ~PclGreedyProjection();
    PclGreedyProjection(const PclGreedyProjection&) = delete;
    PclGreedyProjection& operator=(const PclGreedyProjection&) = delete;

    // The measured step: normals by NormalEstimationOMP on a k-d tree, then GP3 on a second
    // k-d tree over points with normals, into a pcl::PolygonMesh, as PCL's tutorial does it.
    void reconstruct(const GreedyProjectionOptions& options, double meanSpacing);

    // The triangles of the last reconstruct() over the input points (unconnected points stay
    // as isolated vertices), in the order and orientation GP3 gave them.
    IndexedMesh mesh() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// PCL's version, "1.13.0".
const char* pclVersion() noexcept;

}  // namespace lithoscan::bench
