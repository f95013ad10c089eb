// Samplings of a mesh that no scanner of ours makes, for testing the reconstruction on input it
// was not tuned for (issue 17): area-weighted uniform random samples (a Poisson process on the
// surface: close pairs and wide gaps, unlike the blue noise of scan_sampler.h), a density that
// varies along the tool, gaussian noise in units of the local spacing, a few outliers, and
// parallel profile rows in any direction (a laser line scanner's pattern). Each point keeps the
// face it came from, so that ground truth is known.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"
#include "synthetic/scan_sampler.h"

namespace lithoscan::synth {

struct RandomSampleOptions {
    std::size_t count = 100'000;   // points before outliers
    // Density along the mesh's longest axis grows geometrically from one end to the other by this
    // factor (1: uniform). 10 gives the 10:1 variation of a scan whose heads overlap unevenly.
    double densityRatio = 1.0;
    // Standard deviation of gaussian noise along the normal, as a fraction of the local mean
    // nearest-neighbour distance of a Poisson process of that density (0.5 / sqrt(density)).
    double noiseOfSpacing = 0.0;
    std::size_t outliers = 0;      // points drawn uniformly in the bounding box grown by 20 %
    std::uint64_t seed = 1;
};

// Independent area-weighted samples (with the density profile). Normals are the faces' true
// normals; an outlier's normal is zero and its source face UINT32_MAX. Throws InvalidArgument
// for an empty mesh, a zero count or a density ratio below 1.
SampledCloud sampleRandom(const IndexedMesh& mesh, const RandomSampleOptions& options = {});

struct RowSampleOptions {
    double rowSpacing = 0.3;     // mm between the parallel cutting planes
    double pointSpacing = 0.1;   // mm between the points of a row, measured along `along`
    Eigen::Vector3d along = Eigen::Vector3d::UnitX();   // the rows' direction
    Eigen::Vector3d across = Eigen::Vector3d::UnitY();  // the direction the rows step in
    double noise = 0.0;          // mm along the normal
    std::uint64_t seed = 1;
};

// Profile rows: the mesh cut by planes across `across` every rowSpacing, each cut sampled where its
// coordinate along `along` (made orthogonal to `across`) is a multiple of pointSpacing. Rows are
// uneven on a curved surface, as a profile scanner's are: dense where the surface turns away.
SampledCloud sampleRows(const IndexedMesh& mesh, const RowSampleOptions& options = {});

}  // namespace lithoscan::synth
