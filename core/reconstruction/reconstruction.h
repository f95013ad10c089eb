// Surface reconstruction of one artifact's point cloud: Gopi's projection-based lower
// dimensional localized Delaunay triangulation (Gopi, Krishnan and Silva, Eurographics 2000;
// seed paper section II) with the paper's point-cloud slicing into layers for sharp edges
// (section IV, steps 1-9).
//
//   1. k nearest neighbours of every sample (KnnIndex)
//   2. normals by PCA (unsigned: the local triangulation does not need their sign)
//   3-5. candidates in the sphere of influence, mapped to the tangent plane by rotation, and
//      the 2D Delaunay neighbours of each sample (local_delaunay.h)
//   6. triangles agreed between the samples' neighbour rings (triangle_assembly.h)
// With layers: the cloud is split along the slicing polyline (layer_slicing.h); layer 0 is
// triangulated alone (step 7), its border points join layer 1 (step 8), layer 1 is
// triangulated and its triangles join the first (step 9). Small gaps that disagreeing rings
// leave are closed, then the faces are oriented consistently and outward (orientation.h).
// The same defaults hold on any sampling (issue 17; docs/reconstruction.md, "Any sampling"):
// the spacing comes from the 8th neighbour, rings that k neighbours cannot prove are built from
// a wider search (local_delaunay.h), outliers are left out, and the points the assembly left
// on no triangle are put into the surface (point_insertion.h).
#pragma once

#include <cstddef>
#include <string>

#include "base/progress.h"
#include "geometry/point_cloud.h"
#include "mesh/indexed_mesh.h"
#include "reconstruction/layer_slicing.h"
#include "reconstruction/local_delaunay.h"

namespace lithoscan::recon {

enum class LayerMode { Automatic, On, Off };

struct ReconstructionOptions {
    std::size_t k = 16;          // neighbours searched per sample (step 1); candidates come from these, more where a ring needs them
    float mu = 2.8f;             // sphere of influence radius factor (the paper's m)
    LayerMode layers = LayerMode::Automatic;
    float maxSectorDegrees = 150.f;     // a wider angular gap between ring neighbours is a border
    std::size_t closeLoopsUpTo = 10;    // gaps of at most this many edges are closed (0: none)
    std::size_t closeNarrowLoopsUpTo = 30;  // and narrow ones (strips one edge wide) up to this many
    std::size_t closeSeamLoopsUpTo = 120;  // the same for gaps along the seam of two layers
    float duplicateTolerance = 1e-3f;   // points closer than this times the spacing are merged
    float outlierFactor = 3.f;  // a point this many neighbours' spacings off their plane is left out (0: none)
    LayerSlicingOptions slicing;
};

struct ReconstructionReport {
    std::size_t inputPoints = 0, usedPoints = 0, duplicatePoints = 0, outlierPoints = 0;
    std::size_t insertedPoints = 0;  // left on no triangle by the assembly, then put in the face under them
    std::size_t pointsOnNoTriangle = 0, tooFar = 0, noRoom = 0;
    std::size_t islandFaces = 0;  // faces of tiny components beside the surface, removed
    std::size_t triangles = 0;
    bool layersUsed = false;
    std::size_t layerPoints[2] = {0, 0};
    std::size_t sharedBorderPoints = 0;   // layer-0 border points added to layer 1 (step 8)
    float medianMarginAngleDegrees = 180.f;
    float sharpMarginFraction = 0.f;
    double meanSpacing = 0.0;
    std::size_t widenedRings = 0;  // rings that k neighbours could not prove, built from a wider search
    std::size_t byThree = 0, byTwo = 0, byOne = 0, closedGaps = 0;
    std::size_t openGapsTooLong = 0, openGapsNotSimple = 0, openGapsNotFitting = 0;  // gaps left open
    double secondsNeighbours = 0, secondsNormals = 0, secondsLayers = 0, secondsRings = 0, secondsAssembly = 0,
           secondsGaps = 0, secondsInsertion = 0, secondsOrientation = 0, secondsTotal = 0;
};

// Reconstructs a triangle mesh whose vertices are the cloud's points (duplicates merged); the
// faces are consistently oriented and outward; vertex normals are set from the faces. Throws
// InvalidArgument when the points span no surface (fewer than three, or all on a line).
// The report, when asked for, comes by pointer after the options, as everywhere in core.
IndexedMesh reconstruct(const PointCloud& cloud, const ReconstructionOptions& options = {},
                        ReconstructionReport* report = nullptr, const Progress& progress = {});

}  // namespace lithoscan::recon
