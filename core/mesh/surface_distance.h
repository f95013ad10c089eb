// Distance from points to a reference surface, and the comparison of a mesh with a reference:
// how the tests and benchmarks hold a reconstructed or repaired mesh against the ground truth
// of a synthetic tool.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"

namespace lithoscan {

class KnnIndex;

class SurfaceDistance {
public:
    // The reference must stay alive and unchanged while this object is used.
    explicit SurfaceDistance(const IndexedMesh& reference);
    ~SurfaceDistance();
    SurfaceDistance(SurfaceDistance&&) noexcept;
    SurfaceDistance& operator=(SurfaceDistance&&) noexcept;

    struct Closest {
        float distance;
        std::uint32_t face;  // the reference face the closest point lies on
    };
    // Exact distance to the closest of the triangles around the reference vertices nearest to
    // p. That is the true distance wherever the reference is finer than the distance asked
    // about, which holds for the ground-truth meshes (0.5 mm) against scan errors.
    Closest closest(const Eigen::Vector3f& p) const;

    // The reference faces within `slack` of the closest distance to p: where p lies at a sharp
    // edge of the reference, the faces of both sides.
    void nearFaces(const Eigen::Vector3f& p, float slack, std::vector<std::uint32_t>& out) const;

    const IndexedMesh& reference() const noexcept { return *reference_; }

private:
    // Calls visit(distance, face) for the faces around the reference vertices nearest to p.
    template <class Visit>
    void forEachCandidate(const Eigen::Vector3f& p, Visit&& visit) const;

    const IndexedMesh* reference_;
    std::unique_ptr<KnnIndex> vertexIndex_;
    std::vector<std::uint32_t> faceStart_, faceList_;  // faces around each vertex (CSR)
};

struct SurfaceComparison {
    double medianDistance = 0, p95Distance = 0, maxDistance = 0;  // mm, over vertices and face centres
    // Triangles whose normal points more than 90 degrees away from the reference's normal under
    // them: from the normal of every reference face within `edgeSlack` of the closest, so that
    // at a sharp edge, where the surface under a triangle has the normals of both sides, a
    // triangle that agrees with either side is not counted.
    std::size_t wrongTriangles = 0;
    std::size_t measuredPoints = 0;
};

// edgeSlack: mm; the scan noise is the natural choice (a triangle within the noise of an edge
// cannot be told to lie on one side of it).
SurfaceComparison compareWithReference(const IndexedMesh& mesh, const SurfaceDistance& reference,
                                       float edgeSlack = 0.f);

}  // namespace lithoscan
