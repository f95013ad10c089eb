// Surface reconstruction benchmark of issue 3 ("Speed and memory"): Lithoscan's reconstruct()
// (Gopi's localized Delaunay triangulation with the seed paper's layer slicing, section II and
// IV) against PCL's greedy projection triangulation on the same synthetic scans, and against the
// seed paper's Table 1. One run prints every figure with its ratio to its anchor; nothing here
// passes or fails (DESIGN.md section 3: timings belong in tests/bench, never in a test).
//
// Every measured step runs in a forked child (bench_support_child.h) so that its peak resident
// memory is its own. The clouds are sampled in the parent before forking: they are resident
// when the step starts and so count as its baseline, like a cloud already loaded in the program.
//
// The sampler emits points in random order, which no scanner does and which is the worst case
// for caches; --sorted reorders them along a Morton curve to show what locality is worth.
//
//   bench_reconstruction [--quick] [--markdown] [--repeat N] [--no-pcl] [--sorted] [--timeout S] [--only LABELS]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <tbb/info.h>

#include "bench_support_child.h"
#include "bench_support_table.h"
#include "base/allocator.h"
#include "geometry/knn_index.h"
#include "geometry/spatial_order.h"
#include "mesh/mesh_stats.h"
#include "mesh/orientation.h"
#include "mesh/surface_distance.h"
#include "reconstruction/reconstruction.h"
#include "synthetic/scan_sampler.h"
#include "synthetic/stone_tool.h"
#ifdef LITHOSCAN_WITH_PCL
#include "bench_reconstruction_pcl_support.h"
#endif

namespace {

using namespace lithoscan;
using namespace lithoscan::bench;
using Clock = std::chrono::steady_clock;

// --- What is measured --------------------------------------------------------------------------

constexpr double kNoise = 0.02;       // mm along the normal: the quality conditions
constexpr double kEdgeSlack = 0.05;   // mm: a triangle this close to a sharp edge may follow either side
constexpr std::uint64_t kToolSeed = 1, kSampleSeed = 1;
constexpr std::size_t kWarmupPoints = 3000;

// Issue 3's targets on the 2-core machine.
constexpr double kTargetSecondsFor1M = 2.0;
constexpr double kTargetPclRatio = 10.0;
constexpr double kTargetBytesPerPoint = 400.0;

// The seed paper's Table 1 (Intel Core i5-650, 3.2 GHz, 2010).
struct PaperRow {
    const char* figure;
    double gopiSeconds, layersSeconds;
    std::size_t layersTriangles;
};
constexpr PaperRow kFig7{"Fig. 7", 4.37, 5.3, 248'332};
constexpr PaperRow kFig8{"Fig. 8", 4.49, 5.47, 316'826};
constexpr PaperRow kFig9{"Fig. 9", 22.44, 31.8, 1'269'622};

struct CloudCase {
    const char* label;
    synth::ToolType type;
    double length;  // mm
    std::size_t points;
    bool withPcl;
    const PaperRow* paper = nullptr;
};

// One tool type for the size series, so that the figures scale with the point count rather than
// with the shape; bigger hand axes rather than denser sampling, so that the spacing stays near
// the scanner's 0.1-0.2 mm. The paper's rows use the objects of its figures, at lengths that
// give its point counts at 0.1-0.2 mm.
const std::vector<CloudCase>& allCases() {
    static const std::vector<CloudCase> cases = {
        {"100k", synth::ToolType::Handaxe, 70, 100'000, true},
        {"300k", synth::ToolType::Handaxe, 110, 300'000, true},
        {"1M", synth::ToolType::Handaxe, 150, 1'000'000, true},
        {"paper 126k", synth::ToolType::Arrowhead, 50, 126'046, false, &kFig7},
        {"paper 161k", synth::ToolType::Chopper, 80, 160'801, false, &kFig8},
        {"paper 643k", synth::ToolType::PotFragment, 120, 642'576, false, &kFig9},
    };
    return cases;
}

// A case's cloud and ground truth, made in the parent before any fork.
struct PreparedCloud {
    const CloudCase* spec = nullptr;
    synth::StoneTool tool;
    PointCloud cloud;    // positions only: each method estimates its own normals
    PointCloud warmup;   // a few thousand points of the same tool (see warmUp below)
    double meanSpacing = 0, warmupSpacing = 0;  // mm, measured on the cloud / requested of the sampler
    std::unique_ptr<SurfaceDistance> truth;  // over tool.mesh
};

struct Options {
    bool quick = false, markdown = false, pcl = true, sorted = false;
    int repeat = 3;
    std::chrono::seconds timeout{600};
    std::vector<std::string> only;  // cloud labels to run (all when empty)
};

// Z-order of the points: neighbours in space become mostly neighbours in memory, as in a scan
// that arrives profile by profile.
void sortAlongMortonCurve(PointCloud& cloud) { cloud = cloud.select(mortonOrder(cloud)); }

// Dart throwing gives n = area / (kappa s^2) points at spacing s, kappa 1.427 +- 0.005 on every
// tool type at these densities (measured; about 1.41 at coarse ones). Start from that and correct
// the spacing by sqrt(n / N) until the count is within 0.5 %: usually no correction is needed.
constexpr double kKappa = 1.427;

PreparedCloud prepare(const CloudCase& c, const Options& o) {
    const auto t0 = Clock::now();
    PreparedCloud p;
    p.spec = &c;
    p.tool = synth::makeStoneTool({.type = c.type, .seed = kToolSeed, .length = c.length});
    const double area = computeMeshStats(p.tool.mesh).area;
    auto sample = [&](double spacing) {
        synth::SampledCloud s = synth::sampleScan(p.tool.mesh, {.spacing = spacing, .noise = kNoise, .seed = kSampleSeed});
        s.cloud.dropNormals();  // ground-truth normals would be a gift to either method
        return std::move(s.cloud);
    };
    double spacing = std::sqrt(area / (kKappa * static_cast<double>(c.points)));
    int samplings = 0;
    while (samplings < 4) {
        p.cloud = sample(spacing);
        ++samplings;
        const double ratio = static_cast<double>(p.cloud.size()) / static_cast<double>(c.points);
        if (std::abs(ratio - 1.0) <= 0.005) break;
        spacing *= std::sqrt(ratio);
    }
    p.warmupSpacing = std::sqrt(area / (kKappa * kWarmupPoints));
    p.warmup = sample(p.warmupSpacing);
    if (o.sorted) {
        sortAlongMortonCurve(p.cloud);
        sortAlongMortonCurve(p.warmup);
    }
    p.meanSpacing = meanSpacing(KnnIndex(p.cloud).allNeighbors(1));
    p.truth = std::make_unique<SurfaceDistance>(p.tool.mesh);
    std::fprintf(stderr, "[bench] %-10s %s %.0f mm: %s points at %.3f mm (%d sampling%s, %.1f s)\n", c.label,
                 synth::toolTypeName(c.type), c.length, withThousands(p.cloud.size()).c_str(), p.meanSpacing, samplings, samplings == 1 ? "" : "s",
                 std::chrono::duration<double>(Clock::now() - t0).count());
    return p;
}

// --- Figures that travel back from a child -----------------------------------------------------

struct MeshFigures {
    bool measured = false;
    std::size_t triangles = 0, isolated = 0, boundaryLoops = 0, nonManifold = 0, inconsistent = 0, degenerate = 0,
                components = 0, wrong = 0;
    std::size_t orientationConflicts = 0;  // edges orientFaces could not make agree (oriented copies only)
    bool oriented = false;
    double p95 = 0, max = 0;
};

// Topology as the method delivered the mesh. The distance and wrong-triangle figures need faces
// oriented outward: PCL's follow its normals' arbitrary signs, so for those a copy is oriented
// first with the same pass Lithoscan ends with (orientation.h); without it every inward face
// would count as wrong.
MeshFigures measureMesh(const IndexedMesh& mesh, const SurfaceDistance& truth, bool orientFirst) {
    MeshFigures f;
    f.measured = true;
    const MeshStats s = computeMeshStats(mesh);
    f.triangles = s.faces;
    f.isolated = s.isolatedVertices;
    f.boundaryLoops = s.boundaryLoops;
    f.nonManifold = s.nonManifoldEdges;
    f.inconsistent = s.inconsistentEdges;
    f.degenerate = s.degenerateFaces;
    f.components = s.components;
    SurfaceComparison d;
    if (orientFirst) {
        IndexedMesh oriented = mesh.clone();
        f.orientationConflicts = orientFaces(oriented).conflictingEdges;
        f.oriented = true;
        d = compareWithReference(oriented, truth, static_cast<float>(kEdgeSlack));
    } else {
        d = compareWithReference(mesh, truth, static_cast<float>(kEdgeSlack));
    }
    f.p95 = d.p95Distance;
    f.max = d.maxDistance;
    f.wrong = d.wrongTriangles;
    return f;
}

// Lithoscan's own account of the step (copied out of ReconstructionReport, which need not stay
// trivially copyable).
struct StageFigures {
    double neighbours = 0, normals = 0, layers = 0, rings = 0, assembly = 0, gaps = 0, orientation = 0, total = 0;
    bool layersUsed = false;
};

StageFigures stagesOf(const ReconstructionReport& r) {
    return {r.secondsNeighbours, r.secondsNormals,     r.secondsLayers, r.secondsRings, r.secondsAssembly,
            r.secondsGaps,       r.secondsOrientation, r.secondsTotal,  r.layersUsed};
}

struct StepFigures {
    StageFigures stages;  // Lithoscan only
    MeshFigures mesh;
};

// One measurement of a method on a cloud, over the repeats: median wall time, the figures of
// that run, and the highest peak of all runs.
struct Measurement {
    bool ran = false;
    std::string failure;  // empty when it ran
    StepUsage usage;
    StepFigures figures;
};

// The first reconstruction in a process pays one-time costs that are no property of the
// method: code pages faulted in, worker threads and their stacks, allocator arenas. A few
// thousand points of the same tool take them before the baseline is read, and what they freed
// is given back, so the peak is the step's own data.
template <class F>
void warmUp(F&& f) {
    f();
    releaseFreeMemory();
}

Measurement summarize(std::vector<ChildResult<StepFigures>>& runs) {
    Measurement m;
    for (const auto& r : runs) {
        if (!r.ok()) {
            m.failure = r.outcome == ChildOutcome::TimedOut ? r.message : "failed: " + r.message;
            return m;
        }
    }
    std::vector<std::size_t> order(runs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return runs[a].usage.wallSeconds < runs[b].usage.wallSeconds; });
    const auto& median = runs[order[order.size() / 2]];
    m.ran = true;
    m.usage = median.usage;
    m.figures.stages = median.figures.stages;
    m.figures.mesh = runs.front().figures.mesh;  // the only run that measured the mesh
    for (const auto& r : runs) m.usage.peakBytes = std::max(m.usage.peakBytes, r.usage.peakBytes);
    return m;
}

Measurement measureLithoscan(const PreparedCloud& p, const Options& o) {
    std::vector<ChildResult<StepFigures>> runs;
    for (int i = 0; i < o.repeat; ++i) {
        const bool measureTheMesh = i == 0;  // the output does not change between runs
        runs.push_back(runFiguresInChild<StepFigures>(
            [&](StepMeter& meter) {
                warmUp([&] { reconstruct(p.warmup); });
                StepFigures f{};
                ReconstructionReport report;
                meter.start();
                const IndexedMesh mesh = reconstruct(p.cloud, ReconstructionOptions{}, Progress{}, &report);
                meter.stop();
                f.stages = stagesOf(report);
                if (measureTheMesh) f.mesh = measureMesh(mesh, *p.truth, false);
                return f;
            },
            o.timeout));
        if (!runs.back().ok()) break;
    }
    Measurement m = summarize(runs);
    std::fprintf(stderr, "[bench] %-10s lithoscan: %s\n", p.spec->label,
                 m.ran ? (seconds(m.usage.wallSeconds) + " s").c_str() : m.failure.c_str());
    return m;
}

#ifdef LITHOSCAN_WITH_PCL
Measurement measurePcl(const PreparedCloud& p, const Options& o) {
    const GreedyProjectionOptions gp;
    std::vector<ChildResult<StepFigures>> runs;
    runs.push_back(runFiguresInChild<StepFigures>(
        [&](StepMeter& meter) {
            warmUp([&] {
                PclGreedyProjection w(p.warmup);
                w.reconstruct(gp, p.warmupSpacing);
            });
            PclGreedyProjection pcl(p.cloud);
            releaseFreeMemory();
            meter.start();
            pcl.reconstruct(gp, p.meanSpacing);
            meter.stop();
            StepFigures f{};
            f.mesh = measureMesh(pcl.mesh(), *p.truth, true);
            return f;
        },
        o.timeout));
    Measurement m = summarize(runs);
    std::fprintf(stderr, "[bench] %-10s pcl gp3:   %s\n", p.spec->label,
                 m.ran ? (seconds(m.usage.wallSeconds) + " s").c_str() : m.failure.c_str());
    return m;
}
#endif

// --- Printing ----------------------------------------------------------------------------------

// What the tables need of a cloud once its measurements are done (the cloud itself is freed).
struct CloudSummary {
    const CloudCase* spec = nullptr;
    std::size_t points = 0, truthFaces = 0;
    double meanSpacing = 0;
};

struct Row {
    CloudSummary cloud;
    Measurement lithoscan;
    std::optional<Measurement> pcl;
};

double pointsPerSecond(const Row& r, const Measurement& m) {
    return static_cast<double>(r.cloud.points) / m.usage.wallSeconds;
}
double bytesPerPoint(const Row& r, const Measurement& m) {
    return static_cast<double>(m.usage.peakBytes) / static_cast<double>(r.cloud.points);
}

std::string firstLineOf(const char* path, const char* key) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line))
        if (!key || line.starts_with(key)) return key ? line.substr(line.find(':') + 2) : line;
    return "?";
}

// The 1-minute load average: other work on the machine slows every figure here.
std::string loadAverage() {
    const std::string l = firstLineOf("/proc/loadavg", nullptr);
    return l.substr(0, l.find(' '));
}

std::string pclDescription(const Options& o) {
#ifdef LITHOSCAN_WITH_PCL
    if (!o.pcl) return "PCL: skipped (--no-pcl)";
    const GreedyProjectionOptions g;
    return format("PCL %s: NormalEstimationOMP k %d + GreedyProjectionTriangulation (mu %.1f, radius %.0f x mean "
                  "spacing, %d neighbours, angles %.0f/%.0f/%.0f deg, normal consistency %s), one run",
                  pclVersion(), g.normalK, g.mu, g.radiusOverSpacing, g.maxNeighbours, g.maxSurfaceAngleDeg,
                  g.minAngleDeg, g.maxAngleDeg, g.normalConsistency ? "on" : "off");
#else
    (void)o;
    return "PCL: not built (configure with -DLITHOSCAN_BENCH_PCL=ON)";
#endif
}

void printPreamble(const Options& o, const std::string& loadAtStart, double totalSeconds) {
    std::vector<std::string> lines = {
        "machine: " + firstLineOf("/proc/cpuinfo", "model name") + ", " +
            std::to_string(std::thread::hardware_concurrency()) + " hardware threads, TBB " +
            std::to_string(tbb::info::default_concurrency()) + " threads; load average " + loadAtStart +
            " at start, " + loadAverage() + " at end; whole run " + format("%.0f", totalSeconds) + " s",
        "clouds: synthetic tools (seed " + std::to_string(kToolSeed) + ") sampled by dart throwing with " +
            format("%.2f", kNoise) + " mm normal noise; positions only go in, " +
            (o.sorted ? "sorted along a Morton curve (--sorted)" : "in the sampler's random order (no locality)"),
        "Lithoscan: reconstruct() with default options, " +
            (o.repeat == 1 ? std::string("one run") : "median of " + std::to_string(o.repeat) + " runs (mesh figures from the first)"),
        pclDescription(o),
        "each step in its own forked process; peak memory = ru_maxrss at the end of the step minus VmRSS at its "
        "start (input cloud and ground truth are resident before it: baseline), after a 3k-point warm-up",
    };
    if (o.markdown) {
        std::printf("### Surface reconstruction benchmark\n\n");
        for (const auto& l : lines) std::printf("- %s\n", l.c_str());
    } else {
        std::printf("Surface reconstruction benchmark (issue 3)\n");
        for (const auto& l : lines) std::printf("  %s\n", l.c_str());
    }
    std::printf("\n");
}

void printClouds(const std::vector<Row>& rows, bool md) {
    Table t("Clouds", {{"cloud", true}, {"tool", true}, {"length mm"}, {"truth faces"}, {"points"}, {"mean spacing mm"}});
    for (const Row& r : rows) {
        const auto& c = r.cloud;
        t.addRow({c.spec->label, synth::toolTypeName(c.spec->type), format("%.0f", c.spec->length),
                  withThousands(c.truthFaces), withThousands(c.points),
                  format("%.3f", c.meanSpacing)});
    }
    t.print(stdout, md);
}

void printSpeed(const std::vector<Row>& rows, bool md) {
    Table t("Speed and memory of the whole step (wall clock)",
            {{"cloud", true}, {"method", true}, {"points"}, {"s"}, {"cpu s"}, {"points/s"}, {"peak MiB"}, {"B/point"}});
    auto add = [&](const Row& r, const char* method, const Measurement& m) {
        if (!m.ran) {
            t.addRow({r.cloud.spec->label, method, withThousands(r.cloud.points), m.failure});
            return;
        }
        t.addRow({r.cloud.spec->label, method, withThousands(r.cloud.points), seconds(m.usage.wallSeconds),
                  seconds(m.usage.cpuSeconds), withThousands(static_cast<unsigned long long>(pointsPerSecond(r, m))),
                  format("%.1f", static_cast<double>(m.usage.peakBytes) / (1 << 20)), format("%.0f", bytesPerPoint(r, m))});
    };
    for (const Row& r : rows) {
        add(r, "Lithoscan", r.lithoscan);
        if (r.pcl) add(r, "PCL GP3", *r.pcl);
    }
    t.addNote("cpu s: user + system time of all threads; cpu s / s is the parallelism the step reached");
    t.print(stdout, md);
}

void printStages(const std::vector<Row>& rows, bool md) {
    Table t("Lithoscan stages (seconds, from ReconstructionReport)",
            {{"cloud", true}, {"neighbours"}, {"normals"}, {"layers"}, {"rings"}, {"assembly"}, {"gaps"},
             {"orientation"}, {"total"}, {"layers used", true}});
    for (const Row& r : rows) {
        if (!r.lithoscan.ran) continue;
        const StageFigures& p = r.lithoscan.figures.stages;
        t.addRow({r.cloud.spec->label, seconds(p.neighbours), seconds(p.normals), seconds(p.layers), seconds(p.rings),
                  seconds(p.assembly), seconds(p.gaps), seconds(p.orientation), seconds(p.total),
                  p.layersUsed ? "yes" : "no"});
    }
    t.print(stdout, md);
}

void printMeshes(const std::vector<Row>& rows, bool md) {
    Table t("Meshes against the ground truth",
            {{"cloud", true}, {"method", true}, {"triangles"}, {"isolated pts"}, {"boundary loops"}, {"non-manifold e"},
             {"inconsistent e"}, {"degenerate f"}, {"components"}, {"orient conflicts"}, {"p95 mm"},
             {"max mm"}, {"wrong tris"}});
    auto add = [&](const Row& r, const char* method, const Measurement& m) {
        if (!m.ran || !m.figures.mesh.measured) return;
        const MeshFigures& f = m.figures.mesh;
        t.addRow({r.cloud.spec->label, method, withThousands(f.triangles), withThousands(f.isolated),
                  withThousands(f.boundaryLoops), withThousands(f.nonManifold), withThousands(f.inconsistent),
                  withThousands(f.degenerate), withThousands(f.components),
                  f.oriented ? withThousands(f.orientationConflicts) : "-", format("%.3f", f.p95), format("%.3f", f.max),
                  withThousands(f.wrong)});
    };
    for (const Row& r : rows) {
        add(r, "Lithoscan", r.lithoscan);
        if (r.pcl) add(r, "PCL GP3", *r.pcl);
    }
    t.addNote("topology as each method delivered its mesh; distances over vertices and face centres");
    t.addNote(format("wrong tris: normal more than 90 deg from the ground truth's under it (edge slack %.2f mm); "
                     "PCL's faces follow its unsigned normals, so a copy is oriented outward first (core/mesh/"
                     "orientation, Lithoscan's own last stage)",
                     kEdgeSlack));
    t.addNote("orient conflicts: edges of that copy whose faces could not be made to agree (a non-orientable "
              "patch); faces beyond such a seam may face inward and then count as wrong");
    t.print(stdout, md);
}

void printPaper(const std::vector<Row>& rows, bool md) {
    Table t("Beside the seed paper's Table 1 (Core i5-650, 2010; seconds)",
            {{"object", true}, {"paper points"}, {"points here"}, {"Gopi 2010"}, {"layers 2010"}, {"Lithoscan"},
             {"speed-up vs layers"}, {"speed-up vs Gopi"}, {"layers used", true}, {"paper tris"}, {"tris here"}});
    for (const Row& r : rows) {
        const PaperRow* paper = r.cloud.spec->paper;
        if (!paper || !r.lithoscan.ran) continue;
        const double paperPoints = static_cast<double>(r.cloud.spec->points);
        const double ours = pointsPerSecond(r, r.lithoscan);
        t.addRow({std::string(paper->figure) + " " + synth::toolTypeName(r.cloud.spec->type),
                  withThousands(r.cloud.spec->points), withThousands(r.cloud.points), seconds(paper->gopiSeconds),
                  seconds(paper->layersSeconds), seconds(r.lithoscan.usage.wallSeconds),
                  format("%.1fx", ours / (paperPoints / paper->layersSeconds)),
                  format("%.1fx", ours / (paperPoints / paper->gopiSeconds)),
                  r.lithoscan.figures.stages.layersUsed ? "yes" : "no", withThousands(paper->layersTriangles),
                  withThousands(r.lithoscan.figures.mesh.triangles)});
    }
    t.addNote("speed-ups compare points per second (the sampled counts are within 0.5 % of the paper's); the i5-650 "
              "has 2 cores, 4 threads; the paper does not say whether its implementation used more than one");
    t.print(stdout, md);
}

void printTargets(const std::vector<Row>& rows, const Options& o, bool pclBuilt) {
    Table t("Targets (issue 3)", {{"target", true}, {"cloud", true}, {"measured", true}, {"ratio to anchor", true}});
    bool pclSlow = false;
    for (const Row& r : rows) {
        if (r.cloud.spec->paper) continue;
        const char* label = r.cloud.spec->label;
        const Measurement& m = r.lithoscan;
        if (!m.ran) continue;
        if (r.cloud.spec->points == 1'000'000)
            t.addRow({"1M points in <= 2 s", label, seconds(m.usage.wallSeconds) + " s",
                      format("%.2f of the 2 s target", m.usage.wallSeconds / kTargetSecondsFor1M)});
        if (r.pcl && r.pcl->ran) {
            const double ratio = pointsPerSecond(r, m) / pointsPerSecond(r, *r.pcl);
            t.addRow({">= 10x PCL's throughput", label, format("%.1fx", ratio),
                      format("%.2f of the 10x target", ratio / kTargetPclRatio)});
            pclSlow = pclSlow || r.pcl->usage.wallSeconds > 120;
        } else {
            t.addRow({">= 10x PCL's throughput", label,
                      !pclBuilt ? "PCL not built" : !o.pcl ? "PCL skipped" : r.pcl ? r.pcl->failure : "-", ""});
        }
        t.addRow({"<= 400 B per input point", label, format("%.0f B", bytesPerPoint(r, m)),
                  format("%.2f of the 400 B target", bytesPerPoint(r, m) / kTargetBytesPerPoint)});
    }
    if (o.quick) t.addNote("--quick: only the 100k cloud; the 1M time target is not measured");
    if (pclSlow) t.addNote("PCL took over 120 s on at least one cloud");
    t.addNote("ratios below 1 are within a 'no more than' target; for the PCL ratio above 1 is within it");
    t.print(stdout, o.markdown);
}

// --- Command line ------------------------------------------------------------------------------

[[noreturn]] void usage(int code) {
    std::fprintf(code ? stderr : stdout,
                 "usage: bench_reconstruction [--quick] [--markdown] [--repeat N] [--no-pcl] [--sorted] [--timeout S] [--only LABELS]\n"
                 "  --quick      only the 100k cloud (a smoke run); also LITHOSCAN_BENCH_QUICK=1\n"
                 "  --markdown   print the tables as GitHub markdown for docs/\n"
                 "  --repeat N   Lithoscan runs per cloud, the median is reported (default 3; PCL runs once)\n"
                 "  --no-pcl     skip PCL even when it is built in\n"
                 "  --sorted     feed the points in Morton order instead of the sampler's random order\n"
                 "  --timeout S  kill a measurement that runs longer than S seconds (default 600)\n"
                 "  --only L,..  only the clouds with these labels (100k, 300k, 1M, \"paper 126k\", ...)\n");
    std::exit(code);
}

Options parseOptions(int argc, char** argv) {
    Options o;
    if (const char* q = std::getenv("LITHOSCAN_BENCH_QUICK"); q && *q && std::strcmp(q, "0") != 0) o.quick = true;
    auto number = [&](int& i) {
        if (i + 1 >= argc) usage(2);
        char* end = nullptr;
        const long v = std::strtol(argv[++i], &end, 10);
        if (*end || v < 1) usage(2);
        return v;
    };
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--quick") o.quick = true;
        else if (a == "--markdown") o.markdown = true;
        else if (a == "--no-pcl") o.pcl = false;
        else if (a == "--sorted") o.sorted = true;
        else if (a == "--repeat") o.repeat = static_cast<int>(number(i));
        else if (a == "--timeout") o.timeout = std::chrono::seconds(number(i));
        else if (a == "--only") {
            if (i + 1 >= argc) usage(2);
            std::string list = argv[++i];
            for (std::size_t b = 0, e; b <= list.size(); b = e + 1) {
                e = list.find(',', b);
                if (e == std::string::npos) e = list.size();
                if (e > b) o.only.push_back(list.substr(b, e - b));
            }
        }
        else if (a == "--help" || a == "-h") usage(0);
        else usage(2);
    }
    if (o.quick) o.repeat = 1;
    return o;
}

}  // namespace

int main(int argc, char** argv) {
    // The executables' memory policy (base/allocator.h), for Lithoscan and PCL alike.
    configureProcessMemory(argv);
    const Options o = parseOptions(argc, argv);
#ifdef LITHOSCAN_WITH_PCL
    constexpr bool pclBuilt = true;
#else
    constexpr bool pclBuilt = false;
#endif
    const auto start = Clock::now();
    const std::string loadAtStart = loadAverage();
    std::vector<Row> rows;
    for (const CloudCase& c : allCases()) {
        if (o.quick && c.points != 100'000) continue;
        if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), c.label) == o.only.end()) continue;
        const PreparedCloud p = prepare(c, o);
        Row r{{&c, p.cloud.size(), p.tool.mesh.triangles.size(), p.meanSpacing}, measureLithoscan(p, o), {}};
#ifdef LITHOSCAN_WITH_PCL
        if (c.withPcl && o.pcl) r.pcl = measurePcl(p, o);
#endif
        rows.push_back(std::move(r));
    }

    printPreamble(o, loadAtStart, std::chrono::duration<double>(Clock::now() - start).count());
    printClouds(rows, o.markdown);
    printSpeed(rows, o.markdown);
    printStages(rows, o.markdown);
    printMeshes(rows, o.markdown);
    if (!o.quick) printPaper(rows, o.markdown);
    printTargets(rows, o, pclBuilt);
    return 0;
}
