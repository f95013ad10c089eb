#include "repair/fill_holes.h"

#include <atomic>
#include <algorithm>
#include <chrono>
#include <cstdio>

#include <Eigen/Geometry>

#include <tbb/parallel_for.h>

#include "mesh/vertex_parts.h"
#include "repair/hole_band.h"
#include "repair/hole_detection.h"
#include "repair/vertex_coupling.h"

namespace lithoscan::repair {
namespace {

// Loops that lie inside another loop or have one inside them: the border of a hole and that
// of an island of faces within it. Loop b is inside loop a when b's vertices project inside
// a's border in a's least-squares plane, lie within a's diameter of that plane, and b borders
// another connected part of the surface than a (an island is cut off from what surrounds the
// hole; a small hole on the top face is not an island of the unscanned underside's hole,
// though it may project inside it).
// An island faces the way the surface about its hole does: a loop whose surroundings face the
// other way (a hole on the far side of a thin blade, which projects inside a hole on the near
// side) is no island, and needs no look at the whole mesh's parts.
std::vector<std::uint8_t> nestedLoops(const IndexedMesh& mesh, const VertexFaces& around, const std::vector<Hole>& holes,
                                      const std::vector<std::uint8_t>& skip) {
    const std::size_t n = holes.size();
    std::vector<std::uint8_t> nested(n, 0);
    std::vector<std::pair<std::size_t, std::size_t>> candidates;
    std::vector<Eigen::AlignedBox3f> box(n);
    for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t v : holes[i].loop) box[i].extend(mesh.vertices.position(v));
    std::vector<Eigen::Vector3f> facing(n, Eigen::Vector3f::Zero());  // area-weighted, of the faces at the border
    for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t v : holes[i].loop)
            for (std::uint32_t f : around.of(v)) {
                const Triangle& t = mesh.triangles[f];
                const Eigen::Vector3f p = mesh.vertices.position(t[0]);
                facing[i] += (mesh.vertices.position(t[1]) - p).cross(mesh.vertices.position(t[2]) - p);
            }
    for (std::size_t a = 0; a < n; ++a) {
        std::vector<Eigen::Vector3f> pos;
        std::vector<Eigen::Vector2f> poly;
        FittedPlane plane;
        for (std::size_t b = 0; b < n; ++b) {
            // A loop inside another on a curved face may stand above its box: half a diameter of slack.
            const Eigen::AlignedBox3f reach(box[a].min() - Eigen::Vector3f::Constant(0.5f * float(holes[a].diameter)),
                                            box[a].max() + Eigen::Vector3f::Constant(0.5f * float(holes[a].diameter)));
            if (a == b || skip[a] || skip[b] || !reach.contains(box[b]) || facing[a].dot(facing[b]) <= 0) continue;
            if (poly.empty()) {
                for (std::uint32_t v : holes[a].loop) pos.push_back(mesh.vertices.position(v));
                plane = fitPlane(pos);
                for (const auto& p : pos) poly.push_back(plane.project(p));
            }
            auto inside = [&](const Eigen::Vector3f& p) {  // even-odd rule
                if (std::abs((p - plane.centre).dot(plane.normal)) > holes[a].diameter) return false;
                const Eigen::Vector2f q = plane.project(p);
                bool in = false;
                for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
                    if ((poly[i].y() > q.y()) != (poly[j].y() > q.y()) &&
                        q.x() < poly[j].x() + (q.y() - poly[j].y()) / (poly[i].y() - poly[j].y()) * (poly[i].x() - poly[j].x()))
                        in = !in;
                return in;
            };
            // Every vertex of b: a loop beside a, whose box a's box happens to contain, fails.
            if (std::all_of(holes[b].loop.begin(), holes[b].loop.end(),
                            [&](std::uint32_t v) { return inside(mesh.vertices.position(v)); }))
                candidates.emplace_back(a, b);
        }
    }
    if (candidates.empty()) return nested;  // the usual case: no pass over the whole mesh
    VertexParts parts(mesh.vertices.size(), mesh.triangles);
    for (const auto& [a, b] : candidates)
        if (parts.root(holes[a].loop[0]) != parts.root(holes[b].loop[0])) nested[a] = nested[b] = 1;
    return nested;
}

// Pairs of loops that are the two borders of one band of missing surface (hole_band.h):
// running side by side all along. The parts of the surface need not be separate: on the
// board pipeline's knife the two faces still touch at a few vertices, which the loops share.
// `skip`: loops not to pair (too large).
std::vector<std::pair<std::size_t, std::size_t>> bandPairs(const IndexedMesh& mesh, const std::vector<Hole>& holes,
                                                            const std::vector<std::uint8_t>& skip) {
    const std::size_t n = holes.size();
    const BandOptions bo;
    std::vector<Eigen::AlignedBox3f> box(n);
    for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t v : holes[i].loop) box[i].extend(mesh.vertices.position(v));
    auto positions = [&](std::size_t i) {
        std::vector<Eigen::Vector3f> p;
        p.reserve(holes[i].loop.size());
        for (std::uint32_t v : holes[i].loop) p.push_back(mesh.vertices.position(v));
        return p;
    };
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t a = 0; a < n; ++a) {
        if (skip[a]) continue;
        for (std::size_t b = a + 1; b < n; ++b) {
            if (skip[b]) continue;
            // Side by side all along: each box within the other's, grown by the band's width.
            const float w = bo.maxWidth * 0.5f * float(holes[a].meanEdgeLength + holes[b].meanEdgeLength);
            const Eigen::Vector3f grow = Eigen::Vector3f::Constant(w);
            if (!Eigen::AlignedBox3f(box[a].min() - grow, box[a].max() + grow).contains(box[b]) ||
                !Eigen::AlignedBox3f(box[b].min() - grow, box[b].max() + grow).contains(box[a]))
                continue;
            const std::vector<Eigen::Vector3f> pa = positions(a), pb = positions(b);
            if (!runSideBySide(pa, pb, float(holes[a].meanEdgeLength), float(holes[b].meanEdgeLength), holes[a].diameter,
                               holes[b].diameter, bo))
                continue;
            pairs.emplace_back(a, b);
        }
    }
    return pairs;
}

}  // namespace

HoleFillingReport fillHoles(IndexedMesh& mesh, const HoleFillingOptions& options, const Progress& progress) {
    const auto start = std::chrono::steady_clock::now();
    HoleFillingReport report;
    progress.report(0.0, "finding holes");
    const VertexFaces around = borderVertexFaces(mesh);
    const std::vector<Hole> holes = findHoles(mesh, around);
    report.holesFound = holes.size();
    std::vector<std::size_t> chosen;
    std::vector<std::uint8_t> large(holes.size(), 0);
    for (std::size_t i = 0; i < holes.size(); ++i) {
        const bool tooMany = options.maxHoleEdges > 0 && holes[i].edges() > options.maxHoleEdges;
        const bool tooWide = options.maxHoleDiameter > 0 && holes[i].diameter > options.maxHoleDiameter;
        large[i] = tooMany || tooWide ? 1 : 0;
    }
    // Loops of bands first (they may also project inside each other), then islands: both are
    // left open.
    const auto bands = bandPairs(mesh, holes, large);
    std::vector<std::uint8_t> inBand(holes.size(), 0);
    for (const auto& [a, b] : bands) inBand[a] = inBand[b] = 1;
    std::vector<std::uint8_t> skipNested = large;
    for (std::size_t i = 0; i < holes.size(); ++i) skipNested[i] |= inBand[i];
    const std::vector<std::uint8_t> nested = nestedLoops(mesh, around, holes, skipNested);
    for (std::size_t i = 0; i < holes.size(); ++i) {
        if (large[i]) ++report.holesTooLarge;
        else if (inBand[i]) ++report.bandLoops;
        else if (nested[i]) ++report.nestedLoops;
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
    // Every array grows once, to its final size (push_back's doubling would copy the mesh's
    // arrays into twice their size).
    std::size_t addedPoints = 0, addedFaces = 0;
    for (const HolePatch& p : patches) addedPoints += p.newPoints.size(), addedFaces += p.faces.size();
    const std::size_t firstNewVertex = mesh.vertices.size();
    const std::size_t firstNewFace = mesh.triangles.size();
    mesh.vertices.reserve(firstNewVertex + addedPoints);
    mesh.triangles.reserve(firstNewFace + addedFaces);
    mesh.faceLabels.reserve(firstNewFace + addedFaces);
    if (!mesh.hasFaceLabels()) mesh.faceLabels.assign(firstNewFace, kLabelNone);
    for (std::size_t i = 0; i < patches.size(); ++i) {
        const HolePatch& p = patches[i];
        if (!p.closed()) {
            const Hole& h = holes[chosen[i]];
            HoleFillingReport::OpenHole o;
            o.edges = h.edges();
            o.perimeter = h.perimeter;
            o.diameter = h.diameter;
            o.rounds = p.rounds;
            o.gaveUp = p.gaveUp;
            char why[240];
            if (p.gaveUp) {
                ++report.holesGivenUp;
                o.openLoops = p.openLoopsAtGiveUp;
                o.openEdges = p.openEdgesAtGiveUp;
                std::snprintf(why, sizeof why,
                              "given up after round %zu: the border still open had grown to %zu edges in %zu loops, %.1f "
                              "times the hole's %zu (no disc-shaped patch fits this loop); left as it was",
                              p.rounds, p.openEdgesAtGiveUp, p.openLoopsAtGiveUp,
                              static_cast<double>(p.openEdgesAtGiveUp) / static_cast<double>(h.edges()), h.edges());
            } else {
                o.openLoops = p.leftOpen;
                std::snprintf(why, sizeof why, "%zu loops still open inside the patch after %zu rounds and the closing", p.leftOpen,
                              p.rounds);
            }
            o.reason = why;
            report.leftOpen.push_back(std::move(o));
        }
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

}  // namespace lithoscan::repair
