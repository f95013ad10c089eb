// Every sample on the surface: the points that step 6's assembly left on no triangle (seed
// paper section II: a point whose ring disagrees with all its neighbours' proposes triangles
// no one else does, and each of them overlaps a face already taken). On scan rows they are a
// few in a million; under noise of half the spacing, or in the clumps of random samples, a few
// in a thousand. Each is a measurement, so it is put in the surface where it projects: into the
// face under it (split in three) or, when it projects next to an edge, into that edge (both
// faces split in two), and Lawson's flips then give it proper faces. Each insertion is tried
// and undone unless every face about the point is proper and faces as the ones it came from.
// A point farther from every face than `maxHeight` spacings is left out (too far), and so is one
// that no split fits (no room).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "geometry/knn_index.h"
#include "mesh/indexed_mesh.h"

namespace lithoscan::recon {

struct PointInsertionOptions {
    float maxHeight = 3.f;     // in units of the point's local spacing
    float minShare = 0.02f;    // smallest barycentric share a new face may keep of the one it splits
    std::size_t nearestVertices = 6;  // faces about this many nearest used vertices are tried
};

struct PointInsertionReport {
    std::size_t leftOut = 0;      // points on no triangle before
    std::size_t intoFaces = 0, intoEdges = 0;
    std::size_t tooFar = 0, noRoom = 0;  // still on no triangle, and why
};

// `faces` consistently oriented; new faces keep the orientation of the ones they replace.
// `index` searches `points`; `spacing` is each point's local spacing.
PointInsertionReport insertLeftOutPoints(std::span<const Eigen::Vector3f> points, const KnnIndex& index,
                                         std::span<const float> spacing, std::vector<Triangle>& faces,
                                         const PointInsertionOptions& options = {});

}  // namespace lithoscan::recon
