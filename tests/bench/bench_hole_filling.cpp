// Hole filling benchmark of issue 4 ("Speed"): Lithoscan's fillHoles (the seed paper's vertex
// coupling, section V, with the reconstruction's triangulation) against CGAL's
// triangulate_refine_and_fair_hole on the same meshes and holes, and against the seed paper's
// Table 2 at its sizes. One run prints times, ratios, topology and distance figures side by
// side; nothing here passes or fails (DESIGN.md section 3).
//
// Meshes: synthetic tools' ground-truth meshes (makeStoneTool) at the resolution that gives
// the paper's point counts, with round holes cut on the faces (away from the margin, so each
// cut is one hole), sized so that the new points add up to the paper's. Distances are those of
// the patches (faces labelled as filled) to the uncut ground truth. Each measurement runs in a
// forked child (bench_support_child.h).
//
// Both sides are timed from the detection of the holes on, over the same holes: ours is
// fillHoles from its start (the faces about the borders, the boundary loops, the patches, their
// append to the mesh); CGAL's is extract_boundary_cycles and one triangulate_refine_and_fair_hole
// per cycle, on a Surface_mesh built before the clock starts (its halfedge structure is CGAL's
// input format, as the indexed mesh is ours). Both meshes are built in the child the same way,
// a vertex and a face at a time, so both have the spare room that appending leaves. Every measurement is repeated (--repeat, each in
// its own child, the three methods interleaved) and the best time is shown: the machine is
// shared, and the best is the one least disturbed. Both run under the executables' memory
// policy (base/allocator.h).
//
//   bench_hole_filling [--quick] [--markdown] [--no-cgal] [--repeat N] [--timeout S] [--only TEXT]
// --only: just the rows whose label contains TEXT (repeatable).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "bench_support_child.h"
#include "bench_support_table.h"
#include "base/allocator.h"
#include "mesh/mesh_stats.h"
#include "mesh/surface_distance.h"
#include "repair/fill_holes.h"
#include "repair/hole_detection.h"
#include "repair/self_intersection.h"
#include "synthetic/punched_holes.h"
#include "synthetic/stone_tool.h"
#ifdef LITHOSCAN_WITH_CGAL
#include "bench_hole_filling_cgal_support.h"
#endif

using namespace lithoscan;
using namespace lithoscan::repair;
using namespace lithoscan::bench;

namespace {

struct Case {
    std::string label;
    synth::ToolType type;
    double length;
    std::size_t points;     // vertices of the mesh (the paper's point count for Table 2 rows)
    std::size_t holes;
    std::size_t newPoints;  // aimed at (the paper's for Table 2 rows)
    double paperSeconds;    // 0: not a Table 2 row
    // Punched rows (issue 17): `holes` holes of 1-150 faces with ragged borders punched into the
    // tool's mesh at edge length `edge` (synthetic/punched_holes.h), re-triangulated unevenly
    // first when `uneven` (a mesh made elsewhere); `points` and `newPoints` are then unused.
    bool punched = false;
    double edge = 0;
    bool uneven = false;
};

struct Prepared {
    const Case* c = nullptr;
    IndexedMesh truth, cut;
    std::size_t holes = 0, faces = 0;
};

Eigen::Vector3f faceCentre(const IndexedMesh& m, std::size_t f) {
    const Triangle& t = m.triangles[f];
    return (m.vertices.position(t[0]) + m.vertices.position(t[1]) + m.vertices.position(t[2])) / 3.f;
}
Eigen::Vector3f faceNormal(const IndexedMesh& m, std::size_t f) {
    const Triangle& t = m.triangles[f];
    const Eigen::Vector3f a = m.vertices.position(t[0]);
    return (m.vertices.position(t[1]) - a).cross(m.vertices.position(t[2]) - a).normalized();
}

Prepared preparePunched(const Case& c) {
    Prepared p;
    p.c = &c;
    synth::ToolOptions o;
    o.type = c.type;
    o.length = c.length;
    o.seed = 1;
    o.targetEdge = c.edge;
    o.maxFaces = 100000000;
    p.truth = synth::makeStoneTool(o).mesh;
    if (c.uneven) p.truth = synth::makeIrregular(p.truth);
    synth::PunchOptions po;
    po.holes = c.holes;
    po.seed = 5;
    synth::PunchedMesh punched = synth::punchHoles(p.truth, po);
    p.cut = std::move(punched.mesh);
    p.holes = findHoles(p.cut).size();
    p.faces = p.cut.triangles.size();
    return p;
}

Prepared prepare(const Case& c) {
    if (c.punched) return preparePunched(c);
    Prepared p;
    p.c = &c;
    synth::ToolOptions o;
    o.type = c.type;
    o.length = c.length;
    o.seed = 1;
    o.targetEdge = 0.5;
    const IndexedMesh coarse = synth::makeStoneTool(o).mesh;
    const double area = computeMeshStats(coarse).area;
    // A triangle mesh has about twice as many faces as vertices: area = V * 2 * (sqrt 3 / 4) e^2.
    o.targetEdge = std::sqrt(area / (0.866 * static_cast<double>(c.points)));
    o.maxFaces = 100000000;
    p.truth = synth::makeStoneTool(o).mesh;
    const double e = o.targetEdge;
    // Hole radius for newPoints / holes points each, area per point 0.866 e^2.
    const double r = std::sqrt(0.866 * e * e * static_cast<double>(c.newPoints) / static_cast<double>(c.holes) / M_PI);
    std::mt19937 rng(11);
    std::uniform_int_distribution<std::size_t> pick(0, p.truth.triangles.size() - 1);
    std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> centres;
    for (int tries = 0; centres.size() < c.holes && tries < 200000; ++tries) {
        const std::size_t f = pick(rng);
        const Eigen::Vector3f x = faceCentre(p.truth, f), n = faceNormal(p.truth, f);
        if (std::abs(n.z()) < 0.8f) continue;  // on a face, not at the margin
        bool apart = true;
        for (const auto& [y, m] : centres) apart = apart && (x - y).norm() > 2 * r + 4 * e;
        if (apart) centres.emplace_back(x, n);
    }
    std::vector<Triangle> kept;
    for (std::size_t f = 0; f < p.truth.triangles.size(); ++f) {
        const Eigen::Vector3f x = faceCentre(p.truth, f), n = faceNormal(p.truth, f);
        bool cut = false;
        for (const auto& [y, m] : centres) cut = cut || ((x - y).norm() < r && n.dot(m) > 0.3f);
        if (!cut) kept.push_back(p.truth.triangles[f]);
    }
    p.cut.vertices = p.truth.vertices.clone();
    p.cut.triangles = std::move(kept);
    p.holes = findHoles(p.cut).size();
    p.faces = p.cut.triangles.size();
    return p;
}

struct Figures {
    double seconds = 0;
    std::size_t holes = 0, filled = 0, newPoints = 0, newTriangles = 0;
    std::size_t boundaryLoops = 0, nonManifold = 0, inconsistent = 0, selfIntersections = 0, wrong = 0;
    std::size_t degenerate = 0;  // new faces without area (mesh_stats' test)
    double p95 = 0, max = 0;
};

void measureResult(const IndexedMesh& truth, const IndexedMesh& result, Figures& f) {
    const MeshStats s = computeMeshStats(result);
    f.boundaryLoops = s.boundaryLoops;
    f.nonManifold = s.nonManifoldEdges;
    f.inconsistent = s.inconsistentEdges;
    std::vector<std::uint32_t> added;
    IndexedMesh patch;
    patch.vertices = result.vertices.clone();
    for (std::uint32_t i = 0; i < result.triangles.size(); ++i)
        if (result.faceLabels[i] == kLabelFilled) {
            added.push_back(i);
            patch.triangles.push_back(result.triangles[i]);
        }
    f.selfIntersections = findSelfIntersections(result, added).pairs;
    f.degenerate = computeMeshStats(patch).degenerateFaces;
    // Only the patch's own vertices: the others lie on the ground truth.
    std::vector<std::uint8_t> used(patch.vertices.size(), 0);
    for (const Triangle& t : patch.triangles)
        for (auto v : t) used[v] = 1;
    std::vector<std::uint32_t> order, remap(patch.vertices.size(), 0);
    for (std::uint32_t v = 0; v < used.size(); ++v)
        if (used[v]) remap[v] = static_cast<std::uint32_t>(order.size()), order.push_back(v);
    for (auto& t : patch.triangles)
        for (auto& v : t) v = remap[v];
    patch.vertices = patch.vertices.select(order);
    const SurfaceComparison cmp = compareWithReference(patch, SurfaceDistance(truth));
    f.p95 = cmp.p95Distance;
    f.max = cmp.maxDistance;
    f.wrong = cmp.wrongTriangles;
}

ChildResult<Figures> runOurs(const Prepared& p, bool fair, std::chrono::seconds timeout) {
    return runFiguresInChild<Figures>(
        [&](StepMeter& meter) {
            // Built as CGAL's Surface_mesh is (cgalFillHoles): a vertex and a face at a time, so
            // that both sides' arrays have the spare room that growing by appending leaves (a
            // clone's are exact, and the append then copies the whole mesh into fresh memory:
            // in a forked child, copy-on-write faults: about 8 ms of the 23 on Fig. 10).
            IndexedMesh m;
            const bool normals = p.cut.vertices.hasNormals();
            for (std::size_t i = 0; i < p.cut.vertices.size(); ++i) {
                if (normals) m.vertices.addPoint(p.cut.vertices.position(i), p.cut.vertices.normal(i));
                else m.vertices.addPoint(p.cut.vertices.position(i));
            }
            for (std::size_t f = 0; f < p.cut.triangles.size(); ++f) {
                m.triangles.push_back(p.cut.triangles[f]);
                if (p.cut.hasFaceLabels()) m.faceLabels.push_back(p.cut.faceLabels[f]);
            }
            HoleFillingOptions o;
            o.fair = fair;
            meter.start();
            const HoleFillingReport r = fillHoles(m, o);
            meter.stop();
            Figures f;
            f.seconds = r.seconds;
            f.holes = r.holesFound;
            f.filled = r.holesFilled;
            f.newPoints = r.newPoints;
            f.newTriangles = r.newTriangles;
            measureResult(p.truth, m, f);
            return f;
        },
        timeout);
}

#ifdef LITHOSCAN_WITH_CGAL
ChildResult<Figures> runCgal(const Prepared& p, std::chrono::seconds timeout) {
    return runFiguresInChild<Figures>(
        [&](StepMeter& meter) {
            CgalFillFigures c;
            meter.start();
            const IndexedMesh m = cgalFillHoles(p.cut, 0, c);
            meter.stop();
            Figures f;
            f.seconds = c.seconds;
            f.holes = c.holes;
            f.filled = c.filled;
            f.newPoints = c.newPoints;
            f.newTriangles = c.newTriangles;
            measureResult(p.truth, m, f);
            return f;
        },
        timeout);
}
#endif

std::string topo(const Figures& f) { return format("%zu/%zu/%zu", f.boundaryLoops, f.nonManifold, f.inconsistent); }

std::string dist(const Figures& f) { return format("%.3f / %.3f", f.p95, f.max); }

std::string closedDeg(const Figures& f) { return format("%zu/%zu", f.filled, f.degenerate); }

}  // namespace

int main(int argc, char** argv) {
    configureProcessMemory(argv);
    bool quick = false, markdown = false, cgal = true;
    long timeout = 600;
    int repeat = 5;
    std::vector<std::string> only;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--quick")) quick = true;
        else if (!std::strcmp(argv[i], "--markdown")) markdown = true;
        else if (!std::strcmp(argv[i], "--no-cgal")) cgal = false;
        else if (!std::strcmp(argv[i], "--timeout") && i + 1 < argc) timeout = std::strtol(argv[++i], nullptr, 10);
        else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only.emplace_back(argv[++i]);
        else {
            std::fprintf(stderr, "usage: bench_hole_filling [--quick] [--markdown] [--no-cgal] [--repeat N] [--timeout S] [--only TEXT]\n");
            return 2;
        }
    }
#ifndef LITHOSCAN_WITH_CGAL
    cgal = false;  // no CGAL in this build: --no-cgal is implied
    (void)cgal;
#endif
    const std::vector<Case> cases = {
        {"hand axe, 25 holes", synth::ToolType::Handaxe, 60, 60000, 25, 2500, 0},
        {"arrowhead, 3 holes", synth::ToolType::Arrowhead, 45, 40000, 3, 1500, 0},
        {"Fig. 7 arrowhead", synth::ToolType::Arrowhead, 47, 126046, 5, 1408, 1.5},
        {"Fig. 8 chopper", synth::ToolType::Chopper, 121, 160801, 6, 2032, 8.64},
        {"Fig. 9 pot fragment", synth::ToolType::PotFragment, 91, 642576, 30, 42190, 83.4},
        {"Fig. 10 knife", synth::ToolType::Knife, 118, 100197, 4, 932, 2.0},
        {"Fig. 12 scraper", synth::ToolType::Scraper, 63, 235991, 5, 1546, 9.66},
        // Issue 17: meshes made elsewhere (uneven), 50-150 punched holes, several resolutions.
        {"punched knife 1.5 mm, uneven", synth::ToolType::Knife, 90, 0, 106, 0, 0, true, 1.5, true},
        {"punched arrowhead 0.8 mm, uneven", synth::ToolType::Arrowhead, 47, 0, 120, 0, 0, true, 0.8, true},
        {"punched hand axe 0.5 mm, uneven", synth::ToolType::Handaxe, 60, 0, 150, 0, 0, true, 0.5, true},
        {"punched scraper 0.3 mm", synth::ToolType::Scraper, 63, 0, 100, 0, 0, true, 0.3, false},
        {"punched pot fragment 0.25 mm, uneven", synth::ToolType::PotFragment, 91, 0, 80, 0, 0, true, 0.25, true},
        {"punched chopper 0.4 mm, uneven", synth::ToolType::Chopper, 121, 0, 130, 0, 0, true, 0.4, true},
    };
    Table t("Hole filling: Lithoscan (vertex coupling) against CGAL triangulate_refine_and_fair_hole",
            {{"mesh", true}, {"vertices"}, {"holes ours/CGAL"}, {"new pts (ours)"}, {"ours s"}, {"ours+fair s"}, {"CGAL s"},
             {"ours/CGAL"}, {"ours+fair/CGAL"}, {"new pts (CGAL)"}, {"si ours"}, {"si ours+fair"}, {"si CGAL"},
             {"open/nm/inc ours"}, {"open/nm/inc ours+fair"}, {"open/nm/inc CGAL"}, {"p95/max mm ours"},
             {"p95/max mm ours+fair"}, {"p95/max mm CGAL"}, {"closed/deg ours"}, {"closed/deg CGAL"}, {"paper s"},
             {"ours+fair/paper"}});
    const auto to = std::chrono::seconds(timeout);
    for (const Case& c : cases) {
        if (quick && (c.points > 200000 || (c.punched && c.edge < 0.3))) continue;
        if (!only.empty() && std::none_of(only.begin(), only.end(), [&](const std::string& w) { return c.label.find(w) != std::string::npos; }))
            continue;
        const Prepared p = prepare(c);
        // Interleaved: run r of each method before run r + 1 of any.
        ChildResult<Figures> ours, fair;
#ifdef LITHOSCAN_WITH_CGAL
        ChildResult<Figures> theirs;
#endif
        for (int r = 0; r < repeat; ++r) {
            auto keep = [](ChildResult<Figures>& into, ChildResult<Figures> run, int i) {
                if (i == 0 || !into.ok()) into = std::move(run);
                else if (run.ok()) into.figures.seconds = std::min(into.figures.seconds, run.figures.seconds);
            };
            keep(ours, runOurs(p, false, to), r);
            keep(fair, runOurs(p, true, to), r);
#ifdef LITHOSCAN_WITH_CGAL
            if (cgal) keep(theirs, runCgal(p, to), r);
#endif
        }
        std::vector<std::string> row{c.label, withThousands(p.cut.vertices.size())};
        if (!ours.ok() || !fair.ok()) {
            row.push_back("failed: " + (ours.ok() ? fair.message : ours.message));
            t.addRow(row);
            continue;
        }
        std::string holes = withThousands(ours.figures.holes) + " / -", cgalS = "-", ratio = "-", ratioFair = "-",
                    cgalPts = "-", cgalSi = "-", cgalTopo = "-", cgalDist = "-", cgalClosed = "-";
#ifdef LITHOSCAN_WITH_CGAL
        if (cgal) {
            const auto& r = theirs;
            if (r.ok()) {
                holes = withThousands(ours.figures.holes) + " / " + withThousands(r.figures.holes);
                cgalS = seconds(r.figures.seconds);
                ratio = format("%.2f", ours.figures.seconds / r.figures.seconds);
                ratioFair = format("%.2f", fair.figures.seconds / r.figures.seconds);
                cgalPts = withThousands(r.figures.newPoints);
                cgalSi = withThousands(r.figures.selfIntersections);
                cgalTopo = topo(r.figures);
                cgalDist = dist(r.figures);
                cgalClosed = closedDeg(r.figures);
            } else {
                cgalS = r.outcome == ChildOutcome::TimedOut ? "> " + std::to_string(timeout) : "failed";
            }
        }
#endif
        row.insert(row.end(), {holes, withThousands(ours.figures.newPoints), seconds(ours.figures.seconds),
                               seconds(fair.figures.seconds), cgalS, ratio, ratioFair, cgalPts,
                               withThousands(ours.figures.selfIntersections), withThousands(fair.figures.selfIntersections),
                               cgalSi, topo(ours.figures), topo(fair.figures), cgalTopo, dist(ours.figures),
                               dist(fair.figures), cgalDist, closedDeg(ours.figures), cgalClosed});
        if (c.paperSeconds > 0) {
            row.push_back(format("%.2f", c.paperSeconds));
            row.push_back(format("%.4f", fair.figures.seconds / c.paperSeconds));
        }
        t.addRow(row);
        std::fprintf(stderr, "done: %s\n", c.label.c_str());
    }
    t.addNote(format("Times: wall seconds from the detection of the holes on, best of %d runs each in its own child, the methods "
                     "interleaved, on a shared 2-core machine. Ours: fillHoles from its start (faces about the borders, "
                     "boundary loops, patches, appended to the mesh). CGAL: extract_boundary_cycles and "
                     "triangulate_refine_and_fair_hole per cycle on a Surface_mesh built before the clock starts. Same holes "
                     "(holes ours/CGAL). ours+fair/CGAL is the like-for-like pair.",
                     repeat));
    t.addNote("si: pairs of faces that intersect, at least one of them new. open/nm/inc: open boundary loops, non-manifold "
              "edges, inconsistent edges after filling. p95/max: distance of the patch (new faces' vertices and centres) to "
              "the uncut ground truth, mm.");
    t.addNote("Paper: Table 2 of the seed paper (Core i5-650, 3.2 GHz); rows 'Fig. N' have the paper's point counts and "
              "aim at its new point counts.");
    t.print(stdout, markdown);
    return 0;
}
