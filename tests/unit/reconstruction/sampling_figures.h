// What the sampling tests (issue 17) measure of a reconstruction against a synthetic tool's true
// mesh: topology, points left out, the share of the true surface the mesh covers, and the
// Hausdorff distance both ways.
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>

#include "mesh/mesh_stats.h"
#include "mesh/surface_distance.h"
#include "synthetic/surface_samples.h"

namespace lithoscan::test {

struct SamplingFigures {
    MeshStats stats;
    double covered = 0;        // share of true-surface samples within `coverDistance` of the mesh
    double hausdorff = 0;      // mm, the larger of both directions
    double diagonal = 0;       // mm, of the true mesh's bounding box
    std::size_t wrong = 0;     // triangles facing away from the truth under them
    double seconds = 0;

    std::string line() const {
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "%zu faces, %zu components, %zu loops, %zu isolated, %zu non-manifold, %zu inconsistent, "
                      "%zu degenerate, covered %.4f, Hausdorff %.3f mm (%.2f %% of diagonal), %zu wrong",
                      stats.faces, stats.components, stats.boundaryLoops, stats.isolatedVertices, stats.nonManifoldEdges,
                      stats.inconsistentEdges, stats.degenerateFaces, covered, hausdorff, 100 * hausdorff / diagonal, wrong);
        return buf;
    }
};

// The mesh without its vertices on no face (they are counted apart: distances are of the surface).
inline IndexedMesh withoutIsolatedVertices(const IndexedMesh& mesh) {
    std::vector<std::uint32_t> id(mesh.vertices.size(), UINT32_MAX), keep;
    for (const Triangle& t : mesh.triangles)
        for (std::uint32_t v : t) id[v] = 0;
    for (std::uint32_t v = 0; v < id.size(); ++v)
        if (id[v] == 0) {
            id[v] = static_cast<std::uint32_t>(keep.size());
            keep.push_back(v);
        }
    IndexedMesh out;
    out.vertices = mesh.vertices.select(keep);
    out.triangles = mesh.triangles;
    for (Triangle& t : out.triangles)
        for (std::uint32_t& v : t) v = id[v];
    return out;
}

inline SamplingFigures measureAgainstTruth(const IndexedMesh& full, const IndexedMesh& truth, double coverDistance,
                                          float edgeSlack) {
    SamplingFigures f;
    f.stats = computeMeshStats(full);
    const IndexedMesh mesh = withoutIsolatedVertices(full);
    Eigen::Vector3f lo = truth.vertices.position(0), hi = lo;
    for (std::size_t i = 0; i < truth.vertices.size(); ++i) {
        lo = lo.cwiseMin(truth.vertices.position(i));
        hi = hi.cwiseMax(truth.vertices.position(i));
    }
    f.diagonal = (hi - lo).norm();
    const SurfaceComparison toTruth = compareWithReference(mesh, SurfaceDistance(truth), edgeSlack);
    f.wrong = toTruth.wrongTriangles;
    f.hausdorff = toTruth.maxDistance;
    if (!mesh.triangles.empty()) {
        const SurfaceDistance fromTruth(mesh);
        const synth::SampledCloud probe = synth::sampleRandom(truth, {.count = 20000, .seed = 99});
        std::size_t near = 0;
        for (std::size_t i = 0; i < probe.cloud.size(); ++i) {
            const float d = fromTruth.closest(probe.cloud.position(i)).distance;
            near += d <= coverDistance;
            f.hausdorff = std::max(f.hausdorff, static_cast<double>(d));
        }
        f.covered = static_cast<double>(near) / static_cast<double>(probe.cloud.size());
    }
    return f;
}

}  // namespace lithoscan::test
