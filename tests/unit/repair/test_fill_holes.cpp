// Hole filling on synthetic tools with holes cut where a scan leaves them (issue 4's quality
// targets): every hole within the limit is closed; the patch stays within two scan spacings of
// the ground truth (one with fairing), is oriented like its surroundings, adds no non-manifold
// or inconsistent edge and no self-intersection; existing faces keep their labels.
#include "repair/fill_holes.h"

#include <gtest/gtest.h>

#include <iostream>
#include <ostream>
#include <random>

#include <tbb/global_control.h>

#include "geometry/knn_index.h"
#include "mesh/mesh_stats.h"
#include "mesh/surface_distance.h"
#include "mesh/vertex_parts.h"
#include "repair/hole_detection.h"
#include "repair/self_intersection.h"
#include "unit/repair/hole_cases.h"
#include "unit/synthetic/mesh_checks.h"

using namespace lithoscan;
using namespace lithoscan::repair;
using namespace lithoscan::test;

namespace {

// A synthetic tool's ground truth at edge length `edge` (no cap on its faces).
synth::StoneTool groundTruth(synth::ToolType type, double length, double edge) {
    synth::ToolOptions to;
    to.type = type;
    to.length = length;
    to.targetEdge = edge;
    to.maxFaces = 100000000;
    return synth::makeStoneTool(to);
}


struct Outcome {
    HoleFillingReport report;
    IndexedMesh mesh;
    SurfaceComparison patch;
};

// Fills `mesh` and checks what every filling must give; returns the figures for the case's own
// bounds.
// `truth` is the ground truth, `uncut` the mesh before the holes were cut; edgeSlack as in
// compareWithReference (a patch face at a sharp edge may lie nearer the other side's face).
Outcome fillAndCheck(const IndexedMesh& truth, const IndexedMesh& uncut, IndexedMesh mesh, std::size_t expectHoles,
                     HoleFillingOptions o = {}, float edgeSlack = 0.f) {
    Outcome out;
    EXPECT_EQ(findHoles(mesh).size(), expectHoles);
    const IndexedMesh before = mesh.clone();
    const Topology t0 = checkTopology(before);
    out.report = fillHoles(mesh, o);
    EXPECT_EQ(out.report.holesFound, expectHoles);
    EXPECT_EQ(out.report.holesFilled, expectHoles);
    EXPECT_EQ(out.report.holesLeftOpen, 0u);
    // Existing vertices, faces and labels untouched; new faces labelled as filled.
    EXPECT_EQ(mesh.triangles.size(), before.triangles.size() + out.report.newTriangles);
    EXPECT_EQ(mesh.vertices.size(), before.vertices.size() + out.report.newPoints);
    for (std::size_t f = 0; f < before.triangles.size(); ++f) {
        EXPECT_EQ(mesh.triangles[f], before.triangles[f]);
        EXPECT_EQ(mesh.faceLabels[f], before.hasFaceLabels() ? before.faceLabels[f] : kLabelNone);
    }
    for (std::size_t f = before.triangles.size(); f < mesh.triangles.size(); ++f) EXPECT_EQ(mesh.faceLabels[f], kLabelFilled);
    // Closed, manifold (edges and vertex fans), consistent, no isolated new vertex.
    const Topology t = checkTopology(mesh);
    EXPECT_EQ(t.boundaryEdges, 0u);
    EXPECT_EQ(t.nonManifoldEdges, 0u);
    EXPECT_EQ(t.misorientedEdges, 0u);
    // Vertex fans: the border vertices' fans closed, no new fault (reconstruction leaves a few
    // vertices whose fans touch at the vertex, away from the holes).
    EXPECT_LE(t.badVertexLinks, checkTopology(uncut).badVertexLinks);
    EXPECT_EQ(t.isolatedVertices, 0u);
    EXPECT_EQ(t.degenerateFaces, 0u);
    const SelfIntersections si = findSelfIntersections(mesh, filledFaces(mesh));
    EXPECT_EQ(si.pairs, 0u) << "first pair " << (si.examples.empty() ? 0 : si.examples[0].first) << " "
                            << (si.examples.empty() ? 0 : si.examples[0].second);
    out.patch = compareWithReference(filledPart(mesh), SurfaceDistance(truth), edgeSlack);
    EXPECT_EQ(out.patch.wrongTriangles, 0u) << "patch faces facing inward";
    std::cout << "holes " << out.report.holesFound << " new points " << out.report.newPoints << " triangles "
              << out.report.newTriangles << " bad links " << t0.badVertexLinks << " -> " << t.badVertexLinks
              << " patch median/p95/max " << out.patch.medianDistance << " " << out.patch.p95Distance << " "
              << out.patch.maxDistance << " fair " << o.fair << " s " << out.report.seconds << "\n";
    out.mesh = std::move(mesh);
    return out;
}
Outcome fillAndCheck(const ScannedTool& tool, IndexedMesh mesh, std::size_t expectHoles, HoleFillingOptions o = {},
                     float edgeSlack = 0.f) {
    return fillAndCheck(tool.truth.mesh, tool.mesh, std::move(mesh), expectHoles, o, edgeSlack);
}

// The sharpest sample of a tool's working edge.
const synth::EdgeAngleSample& sharpestEdge(const synth::StoneTool& tool) {
    const synth::EdgeAngleSample* edge = nullptr;
    for (const auto& s : tool.margin)
        if (s.sharp && s.workingEdge && (!edge || s.angleDeg < edge->angleDeg)) edge = &s;
    EXPECT_NE(edge, nullptr);
    return *edge;
}

const ScannedTool& arrowhead() {
    static const ScannedTool t = scannedTool(synth::ToolType::Arrowhead, 45);
    return t;
}
const ScannedTool& handaxe() {
    static const ScannedTool t = scannedTool(synth::ToolType::Handaxe, 60);
    return t;
}

Eigen::Vector3f lowestPoint(const IndexedMesh& m) {
    Eigen::Vector3f best = m.vertices.position(0);
    for (std::size_t i = 0; i < m.vertices.size(); ++i)
        if (m.vertices.position(i).z() < best.z()) best = m.vertices.position(i);
    return best;
}

}  // namespace

TEST(FillHoles, UnderTheTool) {
    // What the heads below the glass did not see: a patch of the ventral face, 10 mm across.
    const ScannedTool& tool = arrowhead();
    IndexedMesh mesh = tool.mesh.clone();
    const Eigen::Vector3f c = nearestVertex(mesh, lowestPoint(mesh));
    ASSERT_GT(cutFaces(mesh, ball(c, 4.f)), 500u);
    for (bool fair : {false, true}) {
        HoleFillingOptions o;
        o.fair = fair;
        const Outcome r = fillAndCheck(tool, mesh.clone(), 1, o);
        EXPECT_GT(r.report.newPoints, 300u);
        EXPECT_LE(r.patch.maxDistance, (fair ? 1 : 2) * kScanSpacing) << (fair ? "faired" : "smoothed");
    }
}

TEST(FillHoles, OnTheRoundedBreakOfAPotFragment) {
    // A hole that reaches over the rounded break of a sherd (radius 3-5 mm), where the surface
    // turns some 60 degrees across the hole: the paper's straight couples lay a flat cap
    // across it, up to 0.9 mm from the truth on the benchmark's pot fragment (three holes like
    // this one). The couple curves (couple_curve.h) follow the border's tangent planes, so the
    // patch stays within two spacings without fairing. Ground truth at 0.2 mm.
    constexpr double kEdge = 0.2;
    const synth::StoneTool tool = groundTruth(synth::ToolType::PotFragment, 60, kEdge);
    const IndexedMesh& truth = tool.mesh;
    // The face on the break whose normal is nearest to 30 degrees from the top's (+z), in the
    // middle of the sherd's length.
    std::size_t pick = 0;
    float best = 1e9f;
    for (std::size_t f = 0; f < truth.triangles.size(); ++f) {
        const Eigen::Vector3f n = normalOf(truth, f), x = centroid(truth, f);
        const float off = std::abs(n.z() - std::cos(30.f * 3.14159265f / 180.f)) + 0.01f * std::abs(x.x());
        if (n.z() > 0 && off < best) best = off, pick = f;
    }
    const Eigen::Vector3f c = centroid(truth, pick), m = normalOf(truth, pick);
    IndexedMesh mesh = truth.clone();
    ASSERT_GT(cutFaces(mesh,
                       [&](const IndexedMesh& x, std::size_t f) {
                           return (centroid(x, f) - c).norm() < 3.f && normalOf(x, f).dot(m) > 0.3f;
                       }),
              500u);
    for (bool fair : {false, true}) {
        HoleFillingOptions o;
        o.fair = fair;
        const Outcome r = fillAndCheck(truth, truth, mesh.clone(), 1, o);
        EXPECT_LE(r.patch.maxDistance, (fair ? 1 : 2) * kEdge) << (fair ? "faired" : "smoothed");
    }
}

TEST(FillHoles, InAConcavity) {
    // The deepest part of a flake scar (concave): the hole's border is not planar.
    const ScannedTool& tool = handaxe();
    IndexedMesh mesh = tool.mesh.clone();
    // The centre of the largest scar: the mean of its faces in the ground truth.
    std::vector<std::size_t> count(tool.truth.scars.size() + 1, 0);
    for (auto l : tool.truth.mesh.faceLabels)
        if (l > 0) ++count[static_cast<std::size_t>(l)];
    const auto label = static_cast<std::int32_t>(std::max_element(count.begin(), count.end()) - count.begin());
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (std::size_t f = 0; f < tool.truth.mesh.triangles.size(); ++f)
        if (tool.truth.mesh.faceLabels[f] == label) sum += centroid(tool.truth.mesh, f);
    const Eigen::Vector3f c = nearestVertex(mesh, sum / static_cast<float>(count[label]));
    const bool top = tool.truth.scars[label - 1].side == synth::FaceSide::Top;
    ASSERT_GT(cutFaces(mesh, ball(c, 3.f, Eigen::Vector3f(0, 0, top ? 1.f : -1.f), 80.f)), 200u);
    for (bool fair : {false, true}) {
        HoleFillingOptions o;
        o.fair = fair;
        const Outcome r = fillAndCheck(tool, mesh.clone(), 1, o);
        EXPECT_LE(r.patch.maxDistance, (fair ? 1 : 2) * kScanSpacing) << (fair ? "faired" : "smoothed");
    }
}

TEST(FillHoles, NextToTheSharpMargin) {
    // The top face beside the blade's edge, the margin itself kept: the border runs along the
    // crease on one side.
    const ScannedTool& tool = arrowhead();
    IndexedMesh mesh = tool.mesh.clone();
    const Eigen::Vector3f c = sharpestEdge(tool.truth).position;
    // Top faces within 2.5 mm, but not the ones on the crease (within 0.3 mm of the margin height).
    ASSERT_GT(cutFaces(mesh,
                       [&](const IndexedMesh& m, std::size_t f) {
                           const Eigen::Vector3f p = centroid(m, f);
                           return (p - c).norm() < 2.5f && normalOf(m, f).z() > 0.2f && p.z() > c.z() + 0.15f;
                       }),
              50u);
    for (bool fair : {false, true}) {
        HoleFillingOptions o;
        o.fair = fair;
        const Outcome r = fillAndCheck(tool, mesh.clone(), 1, o);
        EXPECT_LE(r.patch.maxDistance, (fair ? 1 : 2) * kScanSpacing) << (fair ? "faired" : "smoothed");
    }
}

TEST(FillHoles, ReachingTheThinBladesMargin) {
    // One face of a thin blade cut right up to the crease of its sharpest working edge (28
    // degrees), the other face kept: the border runs along the margin, where the surface left
    // at each border vertex is the other face, turned some 150 degrees from the patch. The
    // rings once measured the patch's sectors about those vertices' own normals, so they left
    // the strip along the crease open, and its closing folded onto the other face (6 and 9
    // intersecting pairs here, 4 and 5 faces facing inward). On the ground-truth mesh itself,
    // at the benchmark's resolution, where the margin is one exact crease.
    synth::ToolOptions to;
    to.type = synth::ToolType::Arrowhead;
    to.length = 45;
    to.targetEdge = 0.22;
    const synth::StoneTool tool = synth::makeStoneTool(to);
    const Eigen::Vector3f c = sharpestEdge(tool).position;
    for (float side : {1.f, -1.f}) {
        IndexedMesh mesh = tool.mesh.clone();
        ASSERT_GT(cutFaces(mesh,
                           [&](const IndexedMesh& m, std::size_t f) {
                               return (centroid(m, f) - c).norm() < 3.f && side * normalOf(m, f).z() > 0.3f;
                           }),
                  300u);
        for (bool fair : {false, true}) {
            HoleFillingOptions o;
            o.fair = fair;
            const Outcome r = fillAndCheck(tool.mesh, tool.mesh, mesh.clone(), 1, o);
            EXPECT_LE(r.patch.maxDistance, 0.1) << (fair ? "faired" : "smoothed") << " side " << side;
        }
    }
}

TEST(FillHoles, ReachingTheScannedMargin) {
    // The same on a scan (0.2 mm, 0.02 mm noise): the top face cut up to the crease. A patch
    // face on the crease may lie nearer the lower face than the upper within the noise, so
    // faces are held against both sides within the noise.
    const ScannedTool& tool = arrowhead();
    IndexedMesh mesh = tool.mesh.clone();
    const Eigen::Vector3f c = sharpestEdge(tool.truth).position;
    ASSERT_GT(cutFaces(mesh,
                       [&](const IndexedMesh& m, std::size_t f) {
                           return (centroid(m, f) - c).norm() < 3.f && normalOf(m, f).z() > 0.3f;
                       }),
              200u);
    for (bool fair : {false, true}) {
        HoleFillingOptions o;
        o.fair = fair;
        const Outcome r = fillAndCheck(tool, mesh.clone(), 1, o, 0.02f);
        EXPECT_LE(r.patch.maxDistance, (fair ? 1 : 2) * kScanSpacing) << (fair ? "faired" : "smoothed");
    }
}

TEST(FillHoles, AcrossTheSharpEdge) {
    // A ball of 1.5 mm cut out of the sharpest working edge of a thin blade, both faces and the
    // crease between them: the border is one arc on each face. Coupled across, the patch was a
    // flat cap over the edge that the rings could not close (17 intersecting pairs and 87
    // faces facing inward on the knife); with the crease carried across (hole_crease.h) each
    // face is patched on its own and the edge stays sharp. Ground-truth meshes at the
    // benchmark's resolution.
    for (const auto& [type, length] : {std::pair{synth::ToolType::Arrowhead, 45.0}, std::pair{synth::ToolType::Knife, 118.0}}) {
        const synth::StoneTool tool = groundTruth(type, length, 0.22);
        const Eigen::Vector3f c = sharpestEdge(tool).position;
        IndexedMesh mesh = tool.mesh.clone();
        ASSERT_GT(cutFaces(mesh, ball(c, 1.5f)), 100u);
        for (bool fair : {false, true}) {
            HoleFillingOptions o;
            o.fair = fair;
            // A patch face beside the carried crease may lie nearer the other face than its own
            // within the curve's error: faces are held against both sides within 0.02 mm.
            const Outcome r = fillAndCheck(tool.mesh, tool.mesh, mesh.clone(), 1, o, 0.02f);
            EXPECT_LE(r.patch.maxDistance, 0.05) << (fair ? "faired" : "smoothed") << " length " << length;
        }
    }
}

TEST(FillHoles, AHoleWithAnIslandIsLeftOpenAndCounted) {
    // A ring cut out of the top face leaves a disc of faces inside it: two border loops, one
    // inside the other. Each filled on its own, the hole's patch would cover the disc and the
    // disc's border would get a second patch over the first. Both stay open and are counted;
    // a hole elsewhere is filled as usual.
    const ScannedTool& tool = handaxe();
    IndexedMesh mesh = tool.mesh.clone();
    const Eigen::Vector3f c = nearestVertex(mesh, Eigen::Vector3f(-8, 0, 20));
    const Eigen::Vector3f d = nearestVertex(mesh, Eigen::Vector3f(10, 0, 20));
    cutFaces(mesh, [&](const IndexedMesh& m, std::size_t f) {
        const float r = (centroid(m, f) - c).norm();
        return (r > 1.2f && r < 3.f && normalOf(m, f).z() > 0.3f) || (centroid(m, f) - d).norm() < 1.5f;
    });
    ASSERT_EQ(findHoles(mesh).size(), 3u);
    const std::size_t faces = mesh.triangles.size();
    const HoleFillingReport r = fillHoles(mesh);
    EXPECT_EQ(r.holesFound, 3u);
    EXPECT_EQ(r.nestedLoops, 2u);
    EXPECT_EQ(r.holesFilled, 1u);
    EXPECT_EQ(r.holesLeftOpen, 0u);
    EXPECT_EQ(findHoles(mesh).size(), 2u);  // the ring's two borders
    EXPECT_EQ(findSelfIntersections(mesh, filledFaces(mesh)).pairs, 0u);
    EXPECT_EQ(mesh.triangles.size(), faces + r.newTriangles);
}

namespace {

// A knife of the board pipeline's size whose margin the reconstruction did not close: every
// face within `r` of the margin removed, all round the outline, so the upper and the lower
// face are two sheets, each with one border loop running round the whole tool, the loops a
// band's width apart (the board pipeline's small knife: 0.6-1.2 mm at 0.3 mm spacing).
struct OpenMargin {
    synth::StoneTool tool;
    IndexedMesh mesh;
};
OpenMargin knifeWithAnOpenMargin(float r) {
    OpenMargin k;
    synth::ToolOptions to;
    to.type = synth::ToolType::Knife;
    to.length = 45;
    to.targetEdge = 0.3;
    k.tool = synth::makeStoneTool(to);
    std::vector<Eigen::Vector3f> margin;
    for (const auto& s : k.tool.margin) margin.push_back(s.position);
    const KnnIndex index{std::span<const Eigen::Vector3f>(margin)};
    std::vector<Neighbor> near;
    k.mesh = k.tool.mesh.clone();
    cutFaces(k.mesh, [&](const IndexedMesh& m, std::size_t f) {
        index.knn(centroid(m, f), 1, near);
        return std::sqrt(near[0].squaredDistance) < r;
    });
    return k;
}

// The faces of the part (across shared vertices) that holds vertex 0.
std::vector<std::uint8_t> partOfVertexZero(const IndexedMesh& m) {
    VertexParts parts(m.vertices.size(), m.triangles);
    std::vector<std::uint8_t> in(m.triangles.size());
    for (std::size_t f = 0; f < m.triangles.size(); ++f) in[f] = parts.root(m.triangles[f][0]) == parts.root(0) ? 1 : 0;
    return in;
}

}  // namespace

TEST(FillHoles, AnOpenMarginIsLeftOpenAndCounted) {
    // The two loops are the borders of one band of missing surface, the margin. Each filled
    // on its own as a disc got a cap across the whole blade, through it and over the other
    // sheet: with the sheets as reconstruction orients them (both outward) and with the lower
    // one facing inward, as the board pipeline's knife came out of the reconstruction (its
    // sheets share no edge, so each is oriented on its own; there the caps were 8,000 new
    // points, p95 0.48 mm). Both loops stay open and are counted, the mesh as it was.
    for (bool flipLower : {false, true}) {
        OpenMargin k = knifeWithAnOpenMargin(0.45f);
        const auto part = partOfVertexZero(k.mesh);
        ASSERT_GT(std::count(part.begin(), part.end(), 0), 1000);  // two sheets
        ASSERT_GT(std::count(part.begin(), part.end(), 1), 1000);
        if (flipLower)
            for (std::size_t f = 0; f < k.mesh.triangles.size(); ++f)
                if (!part[f]) std::swap(k.mesh.triangles[f][1], k.mesh.triangles[f][2]);
        const auto holes = findHoles(k.mesh);
        ASSERT_EQ(holes.size(), 2u);
        ASSERT_GT(holes[0].diameter, 40.0);
        ASSERT_GT(holes[1].diameter, 40.0);
        // A small hole on the upper face is filled as usual.
        IndexedMesh mesh = k.mesh.clone();
        const Eigen::Vector3f top = nearestVertex(mesh, Eigen::Vector3f(0, 0, 5));
        cutFaces(mesh, ball(top, 1.2f));
        ASSERT_EQ(findHoles(mesh).size(), 3u);
        const IndexedMesh before = mesh.clone();
        const HoleFillingReport r = fillHoles(mesh);
        EXPECT_EQ(r.holesFound, 3u) << "flipped " << flipLower;
        EXPECT_EQ(r.bandLoops, 2u) << "flipped " << flipLower;
        EXPECT_EQ(r.holesFilled, 1u) << "flipped " << flipLower;
        EXPECT_EQ(r.holesLeftOpen, 0u);
        EXPECT_EQ(r.nestedLoops, 0u);
        EXPECT_LT(r.newPoints, 200u) << "flipped " << flipLower;
        ASSERT_EQ(findHoles(mesh).size(), 2u);  // the margin's two loops
        for (std::size_t f = 0; f < before.triangles.size(); ++f) ASSERT_EQ(mesh.triangles[f], before.triangles[f]);
        EXPECT_EQ(findSelfIntersections(mesh, filledFaces(mesh)).pairs, 0u);
        const SurfaceComparison patch = compareWithReference(filledPart(mesh), SurfaceDistance(k.tool.mesh));
        EXPECT_LE(patch.maxDistance, 0.3) << "flipped " << flipLower;  // one spacing (the issue: two)
    }
}

TEST(FillHoles, TwoLongSlitsNearEachOtherAreTwoHoles) {
    // Two long thin slits in one face, 0.9 mm apart, a strip of surface between them: more
    // than four edge lengths apart at their far sides, so no band; each is filled on its own.
    const ScannedTool& tool = handaxe();
    IndexedMesh mesh = tool.mesh.clone();
    const Eigen::Vector3f c = nearestVertex(mesh, Eigen::Vector3f(0, 0, 20));
    cutFaces(mesh, [&](const IndexedMesh& m, std::size_t f) {
        const Eigen::Vector3f d = centroid(m, f) - c;
        if (normalOf(m, f).z() < 0.3f || std::abs(d.x()) > 6.f) return false;
        return std::abs(d.y() - 0.45f) < 0.2f || std::abs(d.y() + 0.45f) < 0.2f;
    });
    ASSERT_EQ(findHoles(mesh).size(), 2u);
    const Outcome r = fillAndCheck(tool, mesh.clone(), 2);
    EXPECT_EQ(r.report.bandLoops, 0u);
    EXPECT_LE(r.patch.maxDistance, 2 * kScanSpacing);
}

TEST(FillHoles, LongThinHole) {
    // A scratch-like strip 16 mm long and 1.2 mm wide across the top face.
    const ScannedTool& tool = handaxe();
    IndexedMesh mesh = tool.mesh.clone();
    ASSERT_GT(cutFaces(mesh,
                       [](const IndexedMesh& m, std::size_t f) {
                           const Eigen::Vector3f p = centroid(m, f);
                           return std::abs(p.y() - 1.f) < 0.6f && std::abs(p.x()) < 8.f && normalOf(m, f).z() > 0.3f;
                       }),
              100u);
    const Outcome r = fillAndCheck(tool, mesh.clone(), 1);
    EXPECT_LE(r.patch.maxDistance, 2 * kScanSpacing);
}

TEST(FillHoles, NonConvexHole) {
    // A C-shaped region of the top face: couples across its mouth run outside the hole.
    const ScannedTool& tool = handaxe();
    IndexedMesh mesh = tool.mesh.clone();
    ASSERT_GT(cutFaces(mesh,
                       [](const IndexedMesh& m, std::size_t f) {
                           const Eigen::Vector3f p = centroid(m, f);
                           if (normalOf(m, f).z() < 0.3f) return false;
                           const float x = p.x() + 5.f, y = p.y();
                           const float rr = std::sqrt(x * x + y * y);
                           // A ring 2.5 mm wide whose mouth opens towards -x: a C round a tongue.
                           return rr > 2.f && rr < 4.5f && !(x < 0.f && std::abs(y) < 1.5f);
                       }),
              200u);
    const Outcome r = fillAndCheck(tool, mesh.clone(), 1);
    EXPECT_LE(r.patch.maxDistance, 2 * kScanSpacing);
    const Outcome f = fillAndCheck(tool, mesh.clone(), 1, [] { HoleFillingOptions o; o.fair = true; return o; }());
    EXPECT_LE(f.patch.maxDistance, kScanSpacing);
}

TEST(FillHoles, ManyHolesOfDifferentSizesAndShapes) {
    const ScannedTool& tool = handaxe();
    IndexedMesh mesh = tool.mesh.clone();
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::size_t> pick(0, mesh.vertices.size() - 1);
    std::uniform_real_distribution<float> radius(0.4f, 2.5f);
    std::vector<std::pair<Eigen::Vector3f, float>> balls;
    while (balls.size() < 25) {
        const Eigen::Vector3f c = mesh.vertices.position(pick(rng));
        if (std::abs(c.z()) < 2.f) continue;  // away from the margin: each cut is one hole
        const float r = radius(rng);
        bool apart = true;
        for (const auto& [d, s] : balls) apart = apart && (d - c).norm() > r + s + 1.5f;
        if (apart) balls.emplace_back(c, r);
    }
    cutFaces(mesh, [&](const IndexedMesh& m, std::size_t f) {
        const Eigen::Vector3f p = centroid(m, f);
        for (std::size_t i = 0; i < balls.size(); ++i) {
            const auto& [c, r] = balls[i];
            // Every third hole is an ellipse three times as long as wide.
            const Eigen::Vector3f d = p - c;
            const float e = i % 3 == 0 ? std::sqrt(d.x() * d.x() / 9.f + d.y() * d.y() + d.z() * d.z()) * 1.7f : d.norm();
            if (e < r) return true;
        }
        return false;
    });
    const std::size_t holes = findHoles(mesh).size();
    EXPECT_GE(holes, 20u);
    const Outcome r = fillAndCheck(tool, mesh.clone(), holes);
    EXPECT_LE(r.patch.maxDistance, 2 * kScanSpacing);
}

TEST(FillHoles, AHoleWhoseOpenBorderGrowsIsGivenUpAndLeftAsItWas) {
    // Fail fast (the board's knife, whose 1,566-edge loop along the margin took 8 rounds and
    // seconds and was left open with 52k new points in 2,600 loops): a hole is given up after
    // a round that leaves more open border than maxOpenGrowth times its own, and stays as it
    // was. The ball across the arrowhead's edge takes more than one round (the crease splits
    // it: the other face is the next round's), so with the threshold at zero it is given up;
    // with the default it is filled.
    const synth::StoneTool tool = groundTruth(synth::ToolType::Arrowhead, 45.0, 0.22);
    IndexedMesh mesh = tool.mesh.clone();
    ASSERT_GT(cutFaces(mesh, ball(sharpestEdge(tool).position, 1.5f)), 100u);
    const std::vector<Hole> before = findHoles(mesh);
    ASSERT_EQ(before.size(), 1u);
    HoleFillingOptions o;
    o.patch.maxOpenGrowth = 1e-9;
    IndexedMesh given = mesh.clone();
    const HoleFillingReport r = fillHoles(given, o);
    EXPECT_EQ(r.holesFound, 1u);
    ASSERT_EQ(r.holesGivenUp, 1u);
    EXPECT_EQ(r.holesLeftOpen, 1u);
    EXPECT_EQ(r.holesFilled, 0u);
    ASSERT_EQ(r.leftOpen.size(), 1u);
    EXPECT_TRUE(r.leftOpen[0].gaveUp);
    EXPECT_EQ(r.leftOpen[0].edges, before[0].edges());
    EXPECT_GT(r.leftOpen[0].openEdges, 0u);
    EXPECT_NE(r.leftOpen[0].reason.find("given up"), std::string::npos);
    // Left as it was: no point, no face, the same loop.
    EXPECT_EQ(r.newPoints, 0u);
    EXPECT_EQ(given.vertices.size(), mesh.vertices.size());
    EXPECT_EQ(given.triangles.size(), mesh.triangles.size());
    const std::vector<Hole> after = findHoles(given);
    ASSERT_EQ(after.size(), 1u);
    EXPECT_EQ(after[0].loop, before[0].loop);
    // With the default threshold the same hole is filled.
    const Outcome filled = fillAndCheck(tool.mesh, tool.mesh, mesh.clone(), 1, {}, 0.02f);
    EXPECT_EQ(filled.report.holesGivenUp, 0u);
    EXPECT_TRUE(filled.report.leftOpen.empty());
}

TEST(FillHoles, LimitLeavesTheUnscannedUndersideOpen) {
    const ScannedTool& tool = arrowhead();
    IndexedMesh mesh = tool.mesh.clone();
    const Eigen::Vector3f low = lowestPoint(mesh);
    cutFaces(mesh, ball(nearestVertex(mesh, low), 9.f, Eigen::Vector3f(0, 0, -1)));  // the underside
    cutFaces(mesh, ball(nearestVertex(mesh, low + Eigen::Vector3f(0, 0, 30)), 1.f));    // a small one on top
    const auto holes = findHoles(mesh);
    ASSERT_EQ(holes.size(), 2u);
    HoleFillingOptions o;
    o.maxHoleEdges = 100;
    const HoleFillingReport r = fillHoles(mesh, o);
    std::cout << holes[0].edges() << " " << holes[1].edges() << " left open " << r.holesLeftOpen << "\n";
    EXPECT_EQ(r.holesFound, 2u);
    EXPECT_EQ(r.holesTooLarge, 1u);
    EXPECT_EQ(r.holesFilled, 1u);
    const auto left = findHoles(mesh);
    ASSERT_EQ(left.size(), 1u);
    EXPECT_GT(left[0].edges(), 100u);
}

TEST(FillHoles, SameResultWhateverTheThreads) {
    const ScannedTool& tool = handaxe();
    IndexedMesh mesh = tool.mesh.clone();
    for (float x : {-15.f, -5.f, 5.f, 15.f}) {
        const Eigen::Vector3f c = nearestVertex(mesh, Eigen::Vector3f(x, 0, 20));
        cutFaces(mesh, ball(c, 2.f));
    }
    IndexedMesh a = mesh.clone(), b = mesh.clone();
    fillHoles(a);
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        fillHoles(b);
    }
    EXPECT_EQ(a.triangles, b.triangles);
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    for (std::size_t i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices.position(i), b.vertices.position(i));
}

TEST(FillHoles, CancelLeavesTheMeshAlone) {
    IndexedMesh mesh = arrowhead().mesh.clone();
    cutFaces(mesh, ball(nearestVertex(mesh, lowestPoint(mesh)), 3.f));
    const IndexedMesh before = mesh.clone();
    std::stop_source stop;
    stop.request_stop();
    EXPECT_THROW(fillHoles(mesh, {}, Progress({}, stop.get_token())), Cancelled);
    EXPECT_EQ(mesh.triangles, before.triangles);
    EXPECT_EQ(mesh.vertices.size(), before.vertices.size());
}
