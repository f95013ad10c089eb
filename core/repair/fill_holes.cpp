#include "repair/fill_holes.h"

#include <atomic>
#include <chrono>

#include <tbb/parallel_for.h>

#include "repair/hole_detection.h"

namespace lithoscan {

HoleFillingReport fillHoles(IndexedMesh& mesh, const HoleFillingOptions& options, const Progress& progress) {
    const auto start = std::chrono::steady_clock::now();
    HoleFillingReport report;
    progress.report(0.0, "finding holes");
    const VertexFaces around = vertexFaces(mesh);
    const std::vector<Hole> holes = findHoles(mesh, around);
    report.holesFound = holes.size();
    std::vector<std::size_t> chosen;
    for (std::size_t i = 0; i < holes.size(); ++i) {
        const bool tooMany = options.maxHoleEdges > 0 && holes[i].edges() > options.maxHoleEdges;
        const bool tooWide = options.maxHoleDiameter > 0 && holes[i].diameter > options.maxHoleDiameter;
        if (tooMany || tooWide) ++report.holesTooLarge;
        else chosen.push_back(i);
    }
    progress.throwIfCancelled();

    HolePatchOptions patchOptions = options.patch;
    patchOptions.smoothingIterations = options.smoothingIterations;
    patchOptions.fair = options.fair;
    std::vector<HolePatch> patches(chosen.size());
    std::atomic<std::size_t> done{0};
    // One task per hole, largest first so that a big hole does not finish last alone.
    std::vector<std::size_t> order(chosen.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return holes[chosen[a]].edges() > holes[chosen[b]].edges(); });
    tbb::parallel_for(std::size_t(0), order.size(), [&](std::size_t i) {
        if (progress.cancelled()) return;
        const std::size_t h = order[i];
        patches[h] = fillHole(mesh, around, holes[chosen[h]], patchOptions);
        progress.report(0.05 + 0.9 * static_cast<double>(++done) / static_cast<double>(order.size()), "filling holes");
    });
    progress.throwIfCancelled();

    // Append in hole order: the same mesh whatever the threads did first.
    const bool hadLabels = mesh.hasFaceLabels();
    if (!hadLabels) mesh.faceLabels.assign(mesh.triangles.size(), kLabelNone);
    const std::size_t firstNewVertex = mesh.vertices.size();
    const std::size_t firstNewFace = mesh.triangles.size();
    for (const HolePatch& p : patches) {
        const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
        for (const auto& q : p.newPoints) mesh.vertices.addPoint(q);
        for (Triangle t : p.faces) {
            for (auto& v : t)
                if (v & kNewVertex) v = base + (v & ~kNewVertex);
            mesh.triangles.push_back(t);
            mesh.faceLabels.push_back(kLabelFilled);
        }
        report.newPoints += p.newPoints.size();
        report.newTriangles += p.faces.size();
        if (p.closed()) ++report.holesFilled;
        else ++report.holesLeftOpen;
    }
    if (mesh.vertices.hasNormals()) {
        // Normals of the new vertices from their faces (area-weighted).
        std::vector<Eigen::Vector3f> n(mesh.vertices.size() - firstNewVertex, Eigen::Vector3f::Zero());
        for (std::size_t f = firstNewFace; f < mesh.triangles.size(); ++f) {
            const Triangle& t = mesh.triangles[f];
            const Eigen::Vector3f a = mesh.vertices.position(t[0]), b = mesh.vertices.position(t[1]),
                                  c = mesh.vertices.position(t[2]);
            const Eigen::Vector3f w = (b - a).cross(c - a);
            for (std::uint32_t v : t)
                if (v >= firstNewVertex) n[v - firstNewVertex] += w;
        }
        for (std::size_t i = 0; i < n.size(); ++i)
            mesh.vertices.setNormal(firstNewVertex + i, n[i].squaredNorm() > 0 ? n[i].normalized() : n[i]);
    }
    progress.report(1.0, "holes filled");
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

}  // namespace lithoscan
