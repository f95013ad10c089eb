// Steps (3)-(5) of Gopi's projection-based reconstruction (Gopi, Krishnan and Silva,
// Eurographics 2000; seed paper section II): for every sample p, the candidate points inside
// its sphere of influence (radius mu * s), their mapping onto the tangent plane at p by a
// rotation about an axis in that plane (which keeps each candidate's distance to p), and the
// 2D Delaunay neighbours of p among the mapped candidates, in counter-clockwise order.
//
// The Delaunay neighbours of p are found without building a triangulation: after inverting the
// mapped candidates about p (w = t / |t|^2), the bisector half-planes of p become the polar
// half-planes x.w <= 1/2, so p's Voronoi cell is bounded exactly by the candidates that are
// vertices of the convex hull of {0} and the inverted points. One hull of k points per sample.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "base/progress.h"
#include "geometry/knn_index.h"

namespace lithoscan::recon {

struct LocalDelaunayOptions {
    // Radius factor of the sphere of influence (the paper's m). Larger closes more gaps in
    // uneven sampling but reaches further across thin parts; 2.5-3 suits scanner data.
    float mu = 2.8f;
    // Consecutive neighbours more than this far apart in angle leave an open sector: the
    // sample is on a border there (regions without samples stay open).
    float maxSectorDegrees = 150.f;
};

// Ring of Delaunay neighbours of every point in CSR form. Neighbours of point i are
// neighbor[offset[i] .. offset[i+1]) in counter-clockwise order about the point's frame
// normal; sectorOpen[j] says that the sector from neighbour j to the next (cyclically) is a
// gap that forms no triangle.
struct LocalRings {
    std::vector<std::uint32_t> offset;
    std::vector<std::uint32_t> neighbor;
    std::vector<std::uint8_t> sectorOpen;

    std::size_t pointCount() const noexcept { return offset.empty() ? 0 : offset.size() - 1; }
    std::span<const std::uint32_t> ring(std::size_t i) const noexcept {
        return {neighbor.data() + offset[i], neighbor.data() + offset[i + 1]};
    }
    std::span<const std::uint8_t> open(std::size_t i) const noexcept {
        return {sectorOpen.data() + offset[i], sectorOpen.data() + offset[i + 1]};
    }
};

// A deterministic orthonormal tangent basis (u, v) with u x v = n.
void tangentBasis(const Eigen::Vector3f& n, Eigen::Vector3f& u, Eigen::Vector3f& v) noexcept;

// Where k neighbours cannot prove a ring (one of its empty circles reaches past the farthest of
// them, or a sector is open and the sphere of influence reaches past it), the ring is built
// again from every point within `radius` of point i that this returns into `out`, nearest first,
// in the same indices as the neighbour rows. On irregular samples (a Poisson process: close
// pairs beside wide voids) a fixed k misses Delaunay neighbours of a third of the points; a
// wider k for all would double the searches of the rest.
using MoreCandidates = std::function<void(std::size_t i, float radius, std::vector<Neighbor>& out)>;

// `points` are the samples, `normals` their (unsigned) normals, `knn` their k nearest
// neighbours (rows as from KnnIndex::allNeighbors), `spacing` each point's local sample
// spacing s.
LocalRings computeLocalRings(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> normals,
                             const NeighborTable& knn, std::span<const float> spacing,
                             const LocalDelaunayOptions& options, const Progress& progress = {},
                             const MoreCandidates* moreCandidates = nullptr, std::size_t* widened = nullptr);

}  // namespace lithoscan::recon
