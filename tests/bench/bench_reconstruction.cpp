// Surface reconstruction benchmark of issues 3 ("Speed and memory") and 17 (random samples):
// Lithoscan's reconstruct() (Gopi's localized Delaunay triangulation with the seed paper's layer
// slicing, section II and IV) against PCL's greedy projection triangulation and CGAL's
// advancing-front reconstruction on the same synthetic clouds, and against the seed paper's
// Table 1. Two samplings of the ground truth: blue noise like the gantry's scan rows ("scan",
// the unprefixed labels) and area-weighted uniform random samples, a Poisson process with its
// close pairs and wide gaps, like clouds from other scanners ("random ..." labels). One run prints
// every figure with its ratio to its anchors; nothing here passes or fails (DESIGN.md section 3:
// timings belong in tests/bench, never in a test).
//
// Every measured step runs in a forked child (bench_support_child.h) so that its peak resident
// memory is its own. The clouds are sampled in the parent before forking: they are resident
// when the step starts and so count as its baseline, like a cloud already loaded in the program.
//
// The sampler emits points in random order, which no scanner does and which is the worst case
// for caches; --sorted reorders them along a Morton curve to show what locality is worth.
//
//   bench_reconstruction [--quick] [--markdown] [--repeat N] [--no-pcl] [--no-cgal] [--sorted] [--timeout S]
//                        [--cgal-timeout S] [--only LABELS]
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
#include "synthetic/surface_samples.h"
#ifdef LITHOSCAN_WITH_PCL
#include "bench_reconstruction_pcl_support.h"
#endif
#ifdef LITHOSCAN_WITH_CGAL
#include "bench_reconstruction_cgal_support.h"
#endif

namespace {

using namespace lithoscan;
using namespace lithoscan::bench;
using Clock = std::chrono::steady_clock;

// --- What is measured --------------------------------------------------------------------------

constexpr double kNoise = 0.02;       // mm along the normal of the scan samples: issue 3's quality conditions
constexpr double kEdgeSlack = 0.05;   // mm: a triangle this close to a sharp edge may follow either side
constexpr std::uint64_t kToolSeed = 1, kSampleSeed = 1;
constexpr std::size_t kWarmupPoints = 3000;

// Area covered: the share of this many random samples of the ground truth (their own seed) that
// lie within kCoverageOfSpacing mean spacings of the reconstructed mesh.
constexpr std::size_t kCoverageSamples = 20'000;
constexpr std::uint64_t kCoverageSeed = 7;
constexpr double kCoverageOfSpacing = 2.0;

// Issue 3's targets on the 2-core machine, and issue 17's on random samples.
constexpr double kTargetSecondsFor1M = 2.0;
constexpr double kTargetPclRatio = 10.0;
constexpr double kTargetCgalRatio = 8.0;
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

enum class Sampling {
    Scan,    // dart throwing (blue noise) with kNoise: what the gantry's merged rows look like
    Random,  // synth::sampleRandom: independent area-weighted samples, no noise
};

const char* samplingName(Sampling s) { return s == Sampling::Scan ? "scan" : "random"; }

struct CloudCase {
    const char* label;
    Sampling sampling;
    synth::ToolType type;
    double length;  // mm; 0: the type's natural length for kToolSeed
    std::size_t points;
    bool withPcl, withCgal;
    bool quick = false;  // one of the --quick clouds
    const PaperRow* paper = nullptr;
};

// One tool type for the size series, so that the figures scale with the point count rather than
// with the shape; bigger hand axes rather than denser sampling, so that the spacing stays near
// the scanner's 0.1-0.2 mm. The random samples use the same hand axes, and one 100k cloud of
// each other tool type at its natural length. The paper's rows use the objects of its figures,
// at lengths that give its point counts at 0.1-0.2 mm.
const std::vector<CloudCase>& allCases() {
    using enum synth::ToolType;
    static const std::vector<CloudCase> cases = {
        {"100k", Sampling::Scan, Handaxe, 70, 100'000, true, true, true},
        {"300k", Sampling::Scan, Handaxe, 110, 300'000, true, true},
        {"1M", Sampling::Scan, Handaxe, 150, 1'000'000, true, true},
        {"random 100k", Sampling::Random, Handaxe, 70, 100'000, true, true, true},
        {"random 1M", Sampling::Random, Handaxe, 150, 1'000'000, true, true},
        {"random 100k arrowhead", Sampling::Random, Arrowhead, 0, 100'000, true, true},
        {"random 100k knife", Sampling::Random, Knife, 0, 100'000, true, true},
        {"random 100k scraper", Sampling::Random, Scraper, 0, 100'000, true, true},
        {"random 100k chopper", Sampling::Random, Chopper, 0, 100'000, true, true},
        {"random 100k pot-fragment", Sampling::Random, PotFragment, 0, 100'000, true, true},
        {"paper 126k", Sampling::Scan, Arrowhead, 50, 126'046, false, false, false, &kFig7},
        {"paper 161k", Sampling::Scan, Chopper, 80, 160'801, false, false, false, &kFig8},
        {"paper 643k", Sampling::Scan, PotFragment, 120, 642'576, false, false, false, &kFig9},
    };
    return cases;
}

// A case's cloud and ground truth, made in the parent before any fork.
struct PreparedCloud {
    const CloudCase* spec = nullptr;
    synth::StoneTool tool;
    PointCloud cloud;    // positions only: each method estimates its own normals
    PointCloud warmup;   // a few thousand points of the same tool and sampling (see warmUp below)
    // mm, measured on the cloud / requested of the sampler (scan) or measured (random)
    double meanSpacing = 0, warmupSpacing = 0;
    std::unique_ptr<SurfaceDistance> truth;  // over tool.mesh
    PointCloud truthSamples;  // kCoverageSamples random points on tool.mesh, for the area covered
};

struct Options {
    bool quick = false, markdown = false, pcl = true, cgal = true, sorted = false;
    int repeat = 3;
    std::chrono::seconds timeout{600};
    std::chrono::seconds cgalTimeout{300};  // AFSR at 1M points may take minutes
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
    int samplings = 0;
    if (c.sampling == Sampling::Scan) {
        auto sample = [&](double spacing) {
            synth::SampledCloud s = synth::sampleScan(p.tool.mesh, {.spacing = spacing, .noise = kNoise, .seed = kSampleSeed});
            s.cloud.dropNormals();  // ground-truth normals would be a gift to any method
            return std::move(s.cloud);
        };
        double spacing = std::sqrt(area / (kKappa * static_cast<double>(c.points)));
        while (samplings < 4) {
            p.cloud = sample(spacing);
            ++samplings;
            const double ratio = static_cast<double>(p.cloud.size()) / static_cast<double>(c.points);
            if (std::abs(ratio - 1.0) <= 0.005) break;
            spacing *= std::sqrt(ratio);
        }
        p.warmupSpacing = std::sqrt(area / (kKappa * kWarmupPoints));
        p.warmup = sample(p.warmupSpacing);
    } else {
        auto sample = [&](std::size_t count) {
            synth::SampledCloud s = synth::sampleRandom(p.tool.mesh, {.count = count, .seed = kSampleSeed});
            s.cloud.dropNormals();
            return std::move(s.cloud);
        };
        p.cloud = sample(c.points);
        samplings = 1;
        p.warmup = sample(kWarmupPoints);
        p.warmupSpacing = meanSpacing(KnnIndex(p.warmup).allNeighbors(1));
    }
    p.truthSamples = synth::sampleRandom(p.tool.mesh, {.count = kCoverageSamples, .seed = kCoverageSeed}).cloud;
    if (o.sorted) {
        sortAlongMortonCurve(p.cloud);
        sortAlongMortonCurve(p.warmup);
    }
    p.meanSpacing = meanSpacing(KnnIndex(p.cloud).allNeighbors(1));
    p.truth = std::make_unique<SurfaceDistance>(p.tool.mesh);
    std::fprintf(stderr, "[bench] %-10s %s %s %.0f mm: %s points at %.3f mm (%d sampling%s, %.1f s)\n", c.label,
                 samplingName(c.sampling), synth::toolTypeName(c.type), p.tool.length, withThousands(p.cloud.size()).c_str(), p.meanSpacing, samplings, samplings == 1 ? "" : "s",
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
    double covered = 0;  // share of the truth's samples within kCoverageOfSpacing spacings of the mesh
    double borderLength = 0;  // mm, summed over the edges of exactly one face
};

// Total length of the mesh's border edges (edges of exactly one face): a loop count alone does
// not tell a pinhole from a blade margin left open all round.
double borderLength(const IndexedMesh& mesh) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    edges.reserve(3 * mesh.triangles.size());
    for (const Triangle& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) edges.emplace_back(std::minmax(t[k], t[(k + 1) % 3]));
    std::sort(edges.begin(), edges.end());
    double length = 0;
    for (std::size_t i = 0, j; i < edges.size(); i = j) {
        for (j = i + 1; j < edges.size() && edges[j] == edges[i]; ++j) {
        }
        if (j - i == 1)
            length += (mesh.vertices.position(edges[i].first) - mesh.vertices.position(edges[i].second)).norm();
    }
    return length;
}

// The mesh's faces over the vertices they use: a SurfaceDistance looks for faces around the
// vertices nearest to a point, and an isolated vertex there would hide a face just beyond it.
IndexedMesh withoutIsolatedVertices(const IndexedMesh& mesh) {
    IndexedMesh out;
    std::vector<std::uint32_t> index(mesh.vertices.size(), UINT32_MAX);
    out.triangles.reserve(mesh.triangles.size());
    for (const Triangle& t : mesh.triangles) {
        Triangle u{};
        for (int k = 0; k < 3; ++k) {
            if (index[t[k]] == UINT32_MAX) {
                index[t[k]] = static_cast<std::uint32_t>(out.vertices.size());
                out.vertices.addPoint(mesh.vertices.position(t[k]));
            }
            u[k] = index[t[k]];
        }
        out.triangles.push_back(u);
    }
    return out;
}

// The share of the true surface the mesh covers: of the truth's random samples, those whose
// distance to the mesh is at most `within`.
double areaCovered(const IndexedMesh& mesh, const PointCloud& truthSamples, double within) {
    const IndexedMesh surface = withoutIsolatedVertices(mesh);
    if (surface.triangles.empty() || truthSamples.size() == 0) return 0;
    const SurfaceDistance distance(surface);
    std::size_t near = 0;
    for (std::size_t i = 0; i < truthSamples.size(); ++i)
        if (distance.closest(truthSamples.position(i)).distance <= within) ++near;
    return static_cast<double>(near) / static_cast<double>(truthSamples.size());
}

// The ground truth's outward normal under each vertex of a mesh: the normal of its closest face.
std::vector<Eigen::Vector3f> truthNormals(const IndexedMesh& mesh, const SurfaceDistance& truth) {
    const IndexedMesh& t = truth.reference();
    std::vector<Eigen::Vector3f> normals(mesh.vertices.size(), Eigen::Vector3f::Zero());
    for (std::size_t i = 0; i < normals.size(); ++i) {
        const std::uint32_t f = truth.closest(mesh.vertices.position(i)).face;
        if (f == UINT32_MAX) continue;
        const Triangle& g = t.triangles[f];
        const Eigen::Vector3f a = t.vertices.position(g[0]), b = t.vertices.position(g[1]), c = t.vertices.position(g[2]);
        normals[i] = (b - a).cross(c - a).normalized();
    }
    return normals;
}

// Topology as the method delivered the mesh. The distance and wrong-triangle figures need faces
// oriented outward: PCL's follow its normals' arbitrary signs and CGAL's the advancing front's
// (each part either way), so for those a copy is oriented first with the same pass Lithoscan
// ends with (orientation.h), each part turned to the side the ground truth's normals favour. The
// signed-volume rule Lithoscan uses without such normals cannot tell the sides of an open sheet
// (a blade face the method did not join to the other across the margin), and half the faces
// would count as wrong for what is only the choice of a side.
MeshFigures measureMesh(const IndexedMesh& mesh, const PreparedCloud& p, bool orientFirst) {
    const SurfaceDistance& truth = *p.truth;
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
        f.orientationConflicts = orientFaces(oriented, truthNormals(oriented, truth)).conflictingEdges;
        f.oriented = true;
        d = compareWithReference(oriented, truth, static_cast<float>(kEdgeSlack));
    } else {
        d = compareWithReference(mesh, truth, static_cast<float>(kEdgeSlack));
    }
    f.p95 = d.p95Distance;
    f.max = d.maxDistance;
    f.wrong = d.wrongTriangles;
    f.covered = areaCovered(mesh, p.truthSamples, kCoverageOfSpacing * p.meanSpacing);
    f.borderLength = borderLength(mesh);
    return f;
}

// Lithoscan's own account of the step (copied out of ReconstructionReport, which need not stay
// trivially copyable).
struct StageFigures {
    double neighbours = 0, normals = 0, layers = 0, rings = 0, assembly = 0, gaps = 0, orientation = 0, total = 0;
    bool layersUsed = false;
};

StageFigures stagesOf(const recon::ReconstructionReport& r) {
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
    std::string failure;  // empty when it ran; "timeout" when killed after timeoutSeconds
    bool timedOut = false;
    double timeoutSeconds = 0;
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
            m.timedOut = r.outcome == ChildOutcome::TimedOut;
            m.failure = m.timedOut ? "timeout" : "failed: " + r.message;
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
                warmUp([&] { recon::reconstruct(p.warmup); });
                StepFigures f{};
                recon::ReconstructionReport report;
                meter.start();
                const IndexedMesh mesh = recon::reconstruct(p.cloud, recon::ReconstructionOptions{}, &report);
                meter.stop();
                f.stages = stagesOf(report);
                if (measureTheMesh) f.mesh = measureMesh(mesh, p, false);
                return f;
            },
            o.timeout));
        if (!runs.back().ok()) break;
    }
    Measurement m = summarize(runs);
    m.timeoutSeconds = static_cast<double>(o.timeout.count());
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
            f.mesh = measureMesh(pcl.mesh(), p, true);
            return f;
        },
        o.timeout));
    Measurement m = summarize(runs);
    m.timeoutSeconds = static_cast<double>(o.timeout.count());
    std::fprintf(stderr, "[bench] %-10s pcl gp3:   %s\n", p.spec->label,
                 m.ran ? (seconds(m.usage.wallSeconds) + " s").c_str() : m.failure.c_str());
    return m;
}
#endif

#ifdef LITHOSCAN_WITH_CGAL
Measurement measureCgal(const PreparedCloud& p, const Options& o) {
    const AdvancingFrontOptions af;
    std::vector<ChildResult<StepFigures>> runs;
    runs.push_back(runFiguresInChild<StepFigures>(
        [&](StepMeter& meter) {
            warmUp([&] {
                CgalAdvancingFront w(p.warmup);
                w.reconstruct(af);
            });
            CgalAdvancingFront cgal(p.cloud);
            releaseFreeMemory();
            meter.start();
            cgal.reconstruct(af);
            meter.stop();
            StepFigures f{};
            f.mesh = measureMesh(cgal.mesh(), p, true);
            return f;
        },
        std::min(o.timeout, o.cgalTimeout)));
    Measurement m = summarize(runs);
    m.timeoutSeconds = static_cast<double>(std::min(o.timeout, o.cgalTimeout).count());
    std::fprintf(stderr, "[bench] %-10s cgal afsr: %s\n", p.spec->label,
                 m.ran ? (seconds(m.usage.wallSeconds) + " s").c_str() : m.failure.c_str());
    return m;
}
#endif

// --- Printing ----------------------------------------------------------------------------------

// What the tables need of a cloud once its measurements are done (the cloud itself is freed).
struct CloudSummary {
    const CloudCase* spec = nullptr;
    std::size_t points = 0, truthFaces = 0;
    double length = 0, meanSpacing = 0;
};

struct Row {
    CloudSummary cloud;
    Measurement lithoscan;
    std::optional<Measurement> pcl, cgal;
};

double pointsPerSecond(const Row& r, const Measurement& m) {
    return static_cast<double>(r.cloud.points) / m.usage.wallSeconds;
}
double bytesPerPoint(const Row& r, const Measurement& m) {
    return static_cast<double>(m.usage.peakBytes) / static_cast<double>(r.cloud.points);
}

// An anchor's time over Lithoscan's on the same cloud ("12.3x"); for an anchor that timed out,
// the lower bound its timeout gives (">150x").
std::string anchorRatio(const Measurement& ours, const Measurement& anchor) {
    if (!ours.ran) return "-";
    if (anchor.ran) return format("%.1fx", anchor.usage.wallSeconds / ours.usage.wallSeconds);
    if (anchor.timedOut) return format(">%.0fx", anchor.timeoutSeconds / ours.usage.wallSeconds);
    return "-";
}

std::string failureText(const Measurement& m) {
    return m.timedOut ? format("timeout (> %.0f s)", m.timeoutSeconds) : m.failure;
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

std::string cgalDescription(const Options& o) {
#ifdef LITHOSCAN_WITH_CGAL
    if (!o.cgal) return "CGAL: skipped (--no-cgal)";
    const AdvancingFrontOptions a;
    return format("CGAL %s: advancing_front_surface_reconstruction on Epick (radius_ratio_bound %.0f, beta %.2f, "
                  "no normals), Delaunay triangulation %s, one run, killed after %lld s",
                  cgalVersion(), a.radiusRatioBound, a.beta,
                  cgalParallel() ? "in parallel (Parallel_tag, TBB)" : "sequential (CGAL without TBB)",
                  static_cast<long long>(std::min(o.timeout, o.cgalTimeout).count()));
#else
    (void)o;
    return "CGAL: not built (configure with -DLITHOSCAN_BENCH_CGAL=ON)";
#endif
}

void printPreamble(const Options& o, const std::string& loadAtStart, double totalSeconds) {
    std::vector<std::string> lines = {
        "machine: " + firstLineOf("/proc/cpuinfo", "model name") + ", " +
            std::to_string(std::thread::hardware_concurrency()) + " hardware threads, TBB " +
            std::to_string(tbb::info::default_concurrency()) + " threads; load average " + loadAtStart +
            " at start, " + loadAverage() + " at end; whole run " + format("%.0f", totalSeconds) + " s",
        "clouds: synthetic tools (seed " + std::to_string(kToolSeed) + "); scan: dart throwing (blue noise) with " +
            format("%.2f", kNoise) + " mm normal noise; random: synth::sampleRandom, area-weighted uniform (a Poisson "
            "process), no noise; positions only go in, " +
            (o.sorted ? "sorted along a Morton curve (--sorted)" : "in the sampler's random order (no locality)"),
        "Lithoscan: reconstruct() with default options, " +
            (o.repeat == 1 ? std::string("one run") : "median of " + std::to_string(o.repeat) + " runs (mesh figures from the first)"),
        pclDescription(o),
        cgalDescription(o),
        "each step in its own forked process; peak memory = ru_maxrss at the end of the step minus VmRSS at its "
        "start (input cloud and ground truth are resident before it: baseline), after a 3k-point warm-up",
    };
    if (o.markdown) {
        std::printf("### Surface reconstruction benchmark\n\n");
        for (const auto& l : lines) std::printf("- %s\n", l.c_str());
    } else {
        std::printf("Surface reconstruction benchmark (issues 3 and 17)\n");
        for (const auto& l : lines) std::printf("  %s\n", l.c_str());
    }
    std::printf("\n");
}

void printClouds(const std::vector<Row>& rows, bool md) {
    Table t("Clouds", {{"cloud", true}, {"sampling", true}, {"tool", true}, {"length mm"}, {"truth faces"}, {"points"},
                       {"mean spacing mm"}});
    for (const Row& r : rows) {
        const auto& c = r.cloud;
        t.addRow({c.spec->label, samplingName(c.spec->sampling), synth::toolTypeName(c.spec->type),
                  format("%.0f", c.length), withThousands(c.truthFaces), withThousands(c.points),
                  format("%.3f", c.meanSpacing)});
    }
    t.addNote("mean spacing: mean distance to the nearest other point");
    t.print(stdout, md);
}

void printSpeed(const std::vector<Row>& rows, bool md) {
    Table t("Speed and memory of the whole step (wall clock)",
            {{"cloud", true}, {"method", true}, {"points"}, {"s"}, {"cpu s"}, {"points/s"}, {"peak MiB"}, {"B/point"},
             {"time / Lithoscan's"}});
    auto add = [&](const Row& r, const char* method, const Measurement& m) {
        const bool anchor = &m != &r.lithoscan;
        if (!m.ran) {
            t.addRow({r.cloud.spec->label, method, withThousands(r.cloud.points), failureText(m), "", "", "", "",
                      anchor ? anchorRatio(r.lithoscan, m) : ""});
            return;
        }
        t.addRow({r.cloud.spec->label, method, withThousands(r.cloud.points), seconds(m.usage.wallSeconds),
                  seconds(m.usage.cpuSeconds), withThousands(static_cast<unsigned long long>(pointsPerSecond(r, m))),
                  format("%.1f", static_cast<double>(m.usage.peakBytes) / (1 << 20)), format("%.0f", bytesPerPoint(r, m)),
                  anchor ? anchorRatio(r.lithoscan, m) : ""});
    };
    for (const Row& r : rows) {
        add(r, "Lithoscan", r.lithoscan);
        if (r.pcl) add(r, "PCL GP3", *r.pcl);
        if (r.cgal) add(r, "CGAL AFSR", *r.cgal);
    }
    t.addNote("cpu s: user + system time of all threads; cpu s / s is the parallelism the step reached");
    t.addNote("time / Lithoscan's: the anchor's wall time over Lithoscan's on the same cloud (> its timeout's bound "
              "when it was killed)");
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
            {{"cloud", true}, {"method", true}, {"triangles"}, {"isolated pts"}, {"boundary loops"}, {"border mm"}, {"non-manifold e"},
             {"inconsistent e"}, {"degenerate f"}, {"components"}, {"orient conflicts"}, {"area covered"},
             {"p95 mm"}, {"max mm"}, {"wrong tris"}});
    auto add = [&](const Row& r, const char* method, const Measurement& m) {
        if (!m.ran || !m.figures.mesh.measured) {
            if (&m != &r.lithoscan && !m.ran) t.addRow({r.cloud.spec->label, method, failureText(m)});
            return;
        }
        const MeshFigures& f = m.figures.mesh;
        t.addRow({r.cloud.spec->label, method, withThousands(f.triangles), withThousands(f.isolated),
                  withThousands(f.boundaryLoops), format("%.1f", f.borderLength), withThousands(f.nonManifold), withThousands(f.inconsistent),
                  withThousands(f.degenerate), withThousands(f.components),
                  f.oriented ? withThousands(f.orientationConflicts) : "-", format("%.4f", f.covered),
                  format("%.4f", f.p95), format("%.4f", f.max), withThousands(f.wrong)});
    };
    for (const Row& r : rows) {
        add(r, "Lithoscan", r.lithoscan);
        if (r.pcl) add(r, "PCL GP3", *r.pcl);
        if (r.cgal) add(r, "CGAL AFSR", *r.cgal);
    }
    t.addNote("topology as each method delivered its mesh; isolated pts: input points on no triangle; distances "
              "(p95, max) from the mesh's vertices and face centres to the ground truth");
    t.addNote(format("area covered: share of %s random samples of the ground truth within %.0f mean spacings of the "
                     "mesh's triangles",
                     withThousands(kCoverageSamples).c_str(), kCoverageOfSpacing));
    t.addNote(format("wrong tris: normal more than 90 deg from the ground truth's under it (edge slack %.2f mm); "
                     "PCL's and CGAL's faces are not oriented outward, so a copy is oriented first (core/mesh/"
                     "orientation, Lithoscan's own last stage), each part to the side the truth's normals favour",
                     kEdgeSlack));
    t.addNote("orient conflicts: edges of that copy whose faces could not be made to agree (a non-orientable "
              "patch); faces beyond such a seam may face inward and then count as wrong. A part that agrees "
              "everywhere can still be half inward: two faces of a blade left apart at the margin and joined by a "
              "fold somewhere (CGAL's on the random hand axe)");
    t.addNote("border mm: total length of the edges of one face; a blade's margin left open shows as a few "
              "loops hundreds of mm long");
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

// One row per anchor ratio target: measured ratio of the anchor's time to ours, and its share of
// the target ("> ..." when the anchor timed out).
void addRatioTarget(Table& t, const Row& r, const std::optional<Measurement>& anchor, const char* target,
                    double goal, bool built, bool enabled, const char* name) {
    const char* label = r.cloud.spec->label;
    if (!built || !enabled || !anchor) {
        t.addRow({target, label, !built ? std::string(name) + " not built" : !enabled ? std::string(name) + " skipped" : "-", ""});
        return;
    }
    const Measurement& m = r.lithoscan;
    if (anchor->ran) {
        const double ratio = anchor->usage.wallSeconds / m.usage.wallSeconds;
        t.addRow({target, label, format("%.1fx", ratio), format("%.2f of the %.0fx target", ratio / goal, goal)});
    } else if (anchor->timedOut) {
        const double bound = anchor->timeoutSeconds / m.usage.wallSeconds;
        t.addRow({target, label, format(">%.0fx", bound), format("> %.2f of the %.0fx target", bound / goal, goal)});
    } else {
        t.addRow({target, label, anchor->failure, ""});
    }
}

void printTargets(const std::vector<Row>& rows, const Options& o, bool pclBuilt, bool cgalBuilt) {
    Table t("Targets (issues 3 and 17)", {{"target", true}, {"cloud", true}, {"measured", true}, {"ratio to anchor", true}});
    bool pclSlow = false;
    for (const Row& r : rows) {
        if (r.cloud.spec->paper) continue;
        const char* label = r.cloud.spec->label;
        const Measurement& m = r.lithoscan;
        if (!m.ran) continue;
        if (r.cloud.spec->points == 1'000'000)
            t.addRow({"1M points in <= 2 s", label, seconds(m.usage.wallSeconds) + " s",
                      format("%.2f of the 2 s target", m.usage.wallSeconds / kTargetSecondsFor1M)});
        addRatioTarget(t, r, r.pcl, ">= 10x PCL's time", kTargetPclRatio, pclBuilt, o.pcl, "PCL");
        pclSlow = pclSlow || (r.pcl && r.pcl->ran && r.pcl->usage.wallSeconds > 120);
        if (r.cloud.spec->sampling == Sampling::Random)
            addRatioTarget(t, r, r.cgal, ">= 8x CGAL AFSR's time", kTargetCgalRatio, cgalBuilt, o.cgal, "CGAL");
        t.addRow({"<= 400 B per input point", label, format("%.0f B", bytesPerPoint(r, m)),
                  format("%.2f of the 400 B target", bytesPerPoint(r, m) / kTargetBytesPerPoint)});
    }
    if (o.quick) t.addNote("--quick: only the 100k clouds of the hand axe; the 1M time target is not measured");
    if (pclSlow) t.addNote("PCL took over 120 s on at least one cloud");
    t.addNote("ratios below 1 are within a 'no more than' target; for the anchors' ratios above 1 is within it; "
              "issue 17's CGAL target is on random samples (CGAL's times on scan rows are in the speed table)");
    t.print(stdout, o.markdown);
}

// --- Command line ------------------------------------------------------------------------------

[[noreturn]] void usage(int code) {
    std::fprintf(code ? stderr : stdout,
                 "usage: bench_reconstruction [--quick] [--markdown] [--repeat N] [--no-pcl] [--no-cgal] [--sorted]\n"
                 "                            [--timeout S] [--cgal-timeout S] [--only LABELS]\n"
                 "  --quick           only the 100k clouds of the hand axe, scan and random (a smoke run); also\n"
                 "                    LITHOSCAN_BENCH_QUICK=1\n"
                 "  --markdown        print the tables as GitHub markdown for docs/\n"
                 "  --repeat N        Lithoscan runs per cloud, the median is reported (default 3; PCL and CGAL run once)\n"
                 "  --no-pcl          skip PCL even when it is built in\n"
                 "  --no-cgal         skip CGAL even when it is built in\n"
                 "  --sorted          feed the points in Morton order instead of the sampler's random order\n"
                 "  --timeout S       kill a measurement that runs longer than S seconds (default 600)\n"
                 "  --cgal-timeout S  the same for CGAL's, which may take minutes at 1M points (default 300)\n"
                 "  --only L,..       only the clouds with these labels (100k, 300k, 1M, \"random 100k\", \"random 1M\",\n"
                 "                    \"random 100k knife\", \"paper 126k\", ...)\n");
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
        else if (a == "--no-cgal") o.cgal = false;
        else if (a == "--sorted") o.sorted = true;
        else if (a == "--repeat") o.repeat = static_cast<int>(number(i));
        else if (a == "--timeout") o.timeout = std::chrono::seconds(number(i));
        else if (a == "--cgal-timeout") o.cgalTimeout = std::chrono::seconds(number(i));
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
    // The executables' memory policy (base/allocator.h), for Lithoscan and the anchors alike.
    configureProcessMemory(argv);
    const Options o = parseOptions(argc, argv);
#ifdef LITHOSCAN_WITH_PCL
    constexpr bool pclBuilt = true;
#else
    constexpr bool pclBuilt = false;
#endif
#ifdef LITHOSCAN_WITH_CGAL
    constexpr bool cgalBuilt = true;
#else
    constexpr bool cgalBuilt = false;
#endif
    const auto start = Clock::now();
    const std::string loadAtStart = loadAverage();
    std::vector<Row> rows;
    for (const CloudCase& c : allCases()) {
        if (o.quick && !c.quick) continue;
        if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), c.label) == o.only.end()) continue;
        const PreparedCloud p = prepare(c, o);
        Row r{{&c, p.cloud.size(), p.tool.mesh.triangles.size(), p.tool.length, p.meanSpacing}, measureLithoscan(p, o), {}, {}};
#ifdef LITHOSCAN_WITH_PCL
        if (c.withPcl && o.pcl) r.pcl = measurePcl(p, o);
#endif
#ifdef LITHOSCAN_WITH_CGAL
        if (c.withCgal && o.cgal) r.cgal = measureCgal(p, o);
#endif
        rows.push_back(std::move(r));
    }

    printPreamble(o, loadAtStart, std::chrono::duration<double>(Clock::now() - start).count());
    printClouds(rows, o.markdown);
    printSpeed(rows, o.markdown);
    printStages(rows, o.markdown);
    printMeshes(rows, o.markdown);
    if (!o.quick) printPaper(rows, o.markdown);
    printTargets(rows, o, pclBuilt, cgalBuilt);
    return 0;
}
