// CGAL's advancing-front surface reconstruction (Cohen-Steiner and Da, "A greedy Delaunay-based
// surface reconstruction algorithm", The Visual Computer 2004; CGAL's
// advancing_front_surface_reconstruction) as the second anchor of the reconstruction benchmark
// (issue 17): points in, index triples out, behind a small interface so that CGAL's headers stay
// in one file. It needs no normals. Only built with LITHOSCAN_BENCH_CGAL: the product never
// links CGAL.
#pragma once

#include <cstddef>
#include <memory>

#include "geometry/point_cloud.h"
#include "mesh/indexed_mesh.h"

namespace lithoscan::bench {

// CGAL's defaults.
struct AdvancingFrontOptions {
    double radiusRatioBound = 5.0;
    double beta = 0.52;  // radians: half the angle of the wedge in which only the radius counts
};

class CgalAdvancingFront {
public:
    // Converts the positions to CGAL's point type (not part of the measured step).
    explicit CgalAdvancingFront(const PointCloud& cloud);
    ~CgalAdvancingFront();
    CgalAdvancingFront(const CgalAdvancingFront&) = delete;
    CgalAdvancingFront& operator=(const CgalAdvancingFront&) = delete;

    // The measured step: the 3D Delaunay triangulation of the points (in parallel when CGAL is
    // linked with TBB) and the advancing front over it, into index triples.
    void reconstruct(const AdvancingFrontOptions& options);

    // The triangles of the last reconstruct() over the input points (points AFSR left out stay
    // as isolated vertices), in the order and orientation it gave them.
    IndexedMesh mesh() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// CGAL's version, "5.5.1".
const char* cgalVersion() noexcept;
// Whether the Delaunay triangulation is built in parallel (CGAL linked with TBB).
bool cgalParallel() noexcept;

}  // namespace lithoscan::bench
