// The reconstruction pipeline of reconstruction.h as the paper's steps, each a function below
// (seed paper section II, Gopi's steps 1-6; section IV, the layers' steps 7-9), with the time
// of each stage: findNeighbours (step 1, with the duplicates and outliers), decideLayers
// (section IV steps 1-6), preparePass (step 2), triangulatePass (steps 3-6), joinBorder
// (step 8), closeRemainingGaps, completeSurface (every sample on a triangle) and
// inCloudOrder (orientation, and the cloud's own order back).
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>

#include <Eigen/Eigenvalues>
#include <tbb/blocked_range.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_for.h>

#include "base/stopwatch.h"
#include "geometry/normals.h"
#include "geometry/spatial_order.h"
#include "mesh/orientation.h"
#include "reconstruction/point_insertion.h"
#include "reconstruction/reconstruction.h"
#include "reconstruction/triangle_assembly.h"

namespace lithoscan::recon {
namespace {

// Local spacing s of the sphere of influence, measured so that it means the same on any
// sampling. The paper's s is p's nearest-neighbour distance, which on irregular samples says
// little about the density: a Poisson process's nearest neighbours are 0.6 times as far as blue
// noise's of the same density, with close pairs beside wide voids. The distance to the 8th
// neighbour depends on the density alone (8 points in a disc of that radius) to within a few
// percent on every sampling; divided by its ratio to the nearest distance in blue noise (1.8,
// measured on the scanner's samples) it is the spacing a scan of that density would have, and
// averaged over the point and its six nearest it is steady against noise and clumps.
constexpr std::size_t kSpacingRank = 8;
// At most this many candidates for a ring built again from a wider search.
constexpr std::size_t kMaxWidenedCandidates = 64;
// Layer 0's gaps are closed before its border joins layer 1 when more than one point in this
// many is on its border.
constexpr std::size_t kBorderShareToClose = 50;
constexpr float kRankOverNearest = 1.95f;

// Each point's spacing from its rank distance alone.
std::vector<float> rankSpacing(const NeighborTable& t) {
    const std::size_t n = t.pointCount();
    std::vector<float> dr(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const auto d2 = t.squaredDistances(i);
            dr[i] = d2.empty() ? 0.f : std::sqrt(d2[std::min(kSpacingRank, d2.size()) - 1]) / kRankOverNearest;
        }
    });
    return dr;
}

double meanRankSpacing(const NeighborTable& t) {
    const std::vector<float> dr = rankSpacing(t);
    double sum = 0;
    for (float d : dr) sum += d;
    return dr.empty() ? 0.0 : sum / static_cast<double>(dr.size());
}

std::vector<float> localSpacing(const NeighborTable& t) {
    const std::size_t n = t.pointCount();
    const std::vector<float> dr = rankSpacing(t);
    std::vector<float> s(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const auto nb = t.neighbors(i);
            const std::size_t m = std::min<std::size_t>(6, nb.size());
            float sum = dr[i];
            for (std::size_t j = 0; j < m; ++j) sum += dr[nb[j]];
            s[i] = sum / static_cast<float>(m + 1);
        }
    });
    return s;
}

// Whether point i lies off the surface its neighbours sample: a stray reflection or dust on the
// glass, whose sphere of influence would reach across the tool. Its rank spacing is well above
// its eight nearest neighbours' median m (a point at the border of a scanned region has about
// 1.4 times its inner neighbours'; a density that changes 10:1 changes over many spacings), and
// it stands more than `factor` times m off the plane of those neighbours (a point at a blade's
// margin lies within about one spacing of theirs).
bool isOutlier(std::uint32_t i, std::span<const Eigen::Vector3f> pts, std::span<const float> rank,
               const NeighborTable& t, float factor) {
    if (!(factor > 0.f)) return false;
    const auto nb = t.neighbors(i);
    std::array<float, 8> r{};
    const std::size_t m = std::min<std::size_t>(r.size(), nb.size());
    if (m < 3) return false;
    for (std::size_t j = 0; j < m; ++j) r[j] = rank[nb[j]];
    std::nth_element(r.begin(), r.begin() + m / 2, r.begin() + m);
    const float median = r[m / 2];
    if (!(rank[i] > 1.5f * median)) return false;
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (std::size_t j = 0; j < m; ++j) mean += pts[nb[j]];
    mean /= static_cast<float>(m);
    Eigen::Matrix3f c = Eigen::Matrix3f::Zero();
    for (std::size_t j = 0; j < m; ++j) {
        const Eigen::Vector3f d = pts[nb[j]] - mean;
        c += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(c);
    const Eigen::Vector3f normal = eig.eigenvectors().col(0);
    return std::abs((pts[i] - mean).dot(normal)) > factor * median;
}

// Islands: components of a few faces beside a surface a hundred times as large, which the
// assembly's rounds leave where a sharp margin's two layers meet (four faces of samples that
// agree among themselves and with no one else). Their points are put into the surface after.
// Returns how many faces went.
std::size_t dropIslands(std::vector<Triangle>& faces, std::size_t vertices) {
    constexpr std::size_t kIslandFaces = 20, kLargerBy = 100;
    std::vector<std::uint32_t> parent(vertices);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (const Triangle& t : faces) {
        const std::uint32_t r = find(t[0]);
        for (int k = 1; k < 3; ++k) {
            const std::uint32_t q = find(t[k]);
            if (q != r) parent[q] = r;
        }
    }
    std::vector<std::uint32_t> count(vertices, 0);
    std::uint32_t largest = 0;
    for (const Triangle& t : faces) largest = std::max(largest, ++count[find(t[0])]);
    if (largest < kIslandFaces * kLargerBy) return 0;
    const std::size_t before = faces.size();
    std::erase_if(faces, [&](const Triangle& t) { return count[find(t[0])] < kIslandFaces; });
    return before - faces.size();
}

// The frame of a border point that both layers share. Its faces of the first layer and the
// ones of the second must not overlap about this normal. At a sharp margin the two layers'
// normals point to opposite sides of the thickness axis, and their bisector, which looks out
// over the edge, separates the two fans; where the split runs through a smooth part of the
// surface the two normals agree and their mean serves.
Eigen::Vector3f borderFrame(Eigen::Vector3f first, Eigen::Vector3f second, const Eigen::Vector3f& thickness) {
    constexpr float kClear = 0.3f;  // |n . t| above this: the normal clearly faces up or down
    if (std::abs(first.dot(thickness)) > kClear && std::abs(second.dot(thickness)) > kClear) {
        if (first.dot(thickness) < 0) first = -first;
        if (second.dot(thickness) > 0) second = -second;
        const Eigen::Vector3f bisector = first + second;
        if (bisector.norm() > 0.2f) return bisector.normalized();
    }
    if (first.dot(second) < 0) second = -second;
    const Eigen::Vector3f mean = first + second;
    return mean.norm() > 0 ? Eigen::Vector3f(mean.normalized()) : first;
}

// The samples the surface is built on, in Morton (Z-curve) order: neighbours in space are
// neighbours in memory, which the k-d tree queries and every per-point loop after them feel
// (scanners and samplers deliver points in no such order).
struct Samples {
    std::vector<std::uint32_t> order;      // the cloud's index of each point in Morton order
    std::vector<std::uint32_t> kept;       // the Morton indices of the samples used
    std::vector<Eigen::Vector3f> points;   // the samples used
    std::optional<KnnIndex> index;         // over `points`
    NeighborTable knn;                     // step 1's rows, in `points`' indices

    // The cloud's index of each sample used.
    std::vector<std::uint32_t> originals() const {
        std::vector<std::uint32_t> out(kept.size());
        for (std::size_t j = 0; j < kept.size(); ++j) out[j] = order[kept[j]];
        return out;
    }
};

// Step 1 once for the whole cloud: the duplicates and the mean spacing come from it, and so do
// the neighbours of every pass (a layer's rows are filtered from it, subsetNeighbors). Then
// duplicates merge (scanners repeat points where heads overlap; a duplicate has no
// tangent-plane direction and no Delaunay cell) and outliers go: a point whose rank spacing is
// several times its neighbours' lies off the surface they sample (a stray reflection, dust on
// the glass), and its sphere of influence would reach across the tool.
Samples findNeighbours(const PointCloud& cloud, const ReconstructionOptions& o, ReconstructionReport& report,
                       const Progress& progress) {
    const ScopedTimer timer(report.secondsNeighbours);
    Samples s;
    s.order = mortonOrder(cloud);
    std::vector<Eigen::Vector3f> input(cloud.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cloud.size(), 65536), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) input[i] = cloud.position(s.order[i]);
    });
    auto built = indexWithNeighbors(input, o.k, progress);
    s.index.emplace(std::move(built.first));
    s.knn = std::move(built.second);
    const float tolerance = o.duplicateTolerance * static_cast<float>(meanSpacing(s.knn));
    const std::vector<float> rank = rankSpacing(s.knn);
    enum : std::uint8_t { kKept, kDuplicate, kOutlier };
    std::vector<std::uint8_t> verdict(input.size());
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, static_cast<std::uint32_t>(input.size()), 16384),
                      [&](const auto& r) {
                          for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
                              bool duplicate = false;
                              const auto nb = s.knn.neighbors(i);
                              const auto d2 = s.knn.squaredDistances(i);
                              for (std::size_t j = 0; j < nb.size() && d2[j] <= tolerance * tolerance; ++j)
                                  if (nb[j] < i) duplicate = true;
                              verdict[i] = duplicate                                         ? kDuplicate
                                           : isOutlier(i, input, rank, s.knn, o.outlierFactor) ? kOutlier
                                                                                             : kKept;
                          }
                      });
    s.kept.reserve(input.size());
    for (std::uint32_t i = 0; i < input.size(); ++i) {
        if (verdict[i] == kKept) s.kept.push_back(i);
        report.duplicatePoints += verdict[i] == kDuplicate;
        report.outlierPoints += verdict[i] == kOutlier;
    }
    if (s.kept.size() != input.size()) {
        // The kept points' rows are filtered from step 1's (subsetNeighbors searches again only
        // where a row lost members), while the index over them is built for the later
        // searches: a search of every row again cost a second per million points, for the few
        // duplicates or outliers that a random sample of a large tool has.
        s.points.resize(s.kept.size());
        for (std::size_t i = 0; i < s.kept.size(); ++i) s.points[i] = input[s.kept[i]];
        std::optional<KnnIndex> keptIndex;
        NeighborTable keptRows;
        tbb::parallel_invoke([&] { keptIndex.emplace(std::span<const Eigen::Vector3f>(s.points)); },
                             [&] { keptRows = subsetNeighbors(*s.index, s.knn, s.kept, o.k, progress); });
        s.index = std::move(keptIndex);
        s.knn = std::move(keptRows);
    } else {
        s.points = std::move(input);
    }
    report.meanSpacing = meanRankSpacing(s.knn);
    report.usedPoints = s.points.size();
    return s;
}

// Section IV steps 1-6 (layer_slicing.h), and whether the layers are used.
LayerSplit decideLayers(std::span<const Eigen::Vector3f> points, const ReconstructionOptions& o,
                        ReconstructionReport& report) {
    const ScopedTimer timer(report.secondsLayers);
    LayerSplit split;
    if (o.layers != LayerMode::Off) {
        split = splitIntoLayers(points, static_cast<float>(report.meanSpacing), o.slicing);
        report.medianMarginAngleDegrees = split.medianEndAngleDegrees;
        report.sharpMarginFraction = split.sharpEndsFraction();
        report.layersUsed = o.layers == LayerMode::On || needsLayers(split, o.slicing);
    }
    return split;
}

struct Pass {
    std::vector<Eigen::Vector3f> points, normals;
    NeighborTable knn;
    std::vector<float> spacing;
};

// Step 2 for a subset of the points, whose neighbours (in the subset's own indices) are given:
// unsigned PCA normals, and each point's local spacing.
Pass preparePass(std::span<const Eigen::Vector3f> all, std::span<const std::uint32_t> subset, NeighborTable knn,
                 std::size_t k, ReconstructionReport& report) {
    const ScopedTimer timer(report.secondsNormals);
    Pass pass;
    pass.points.resize(subset.size());
    for (std::size_t i = 0; i < subset.size(); ++i) pass.points[i] = all[subset[i]];
    pass.knn = std::move(knn);
    PointCloud local(pass.points.size());
    for (std::size_t i = 0; i < pass.points.size(); ++i) local.setPosition(i, pass.points[i]);
    estimateNormals(local, pass.knn, NormalOptions{.k = k, .orientation = NormalOrientation::None});
    pass.normals.resize(pass.points.size());
    for (std::size_t i = 0; i < pass.points.size(); ++i) pass.normals[i] = local.normal(i);
    pass.spacing = localSpacing(pass.knn);
    return pass;
}

// A layer's neighbours among its own points, from step 1's table.
NeighborTable layerNeighbours(const Samples& s, std::span<const std::uint32_t> subset, std::size_t k,
                              ReconstructionReport& report, const Progress& progress) {
    const ScopedTimer timer(report.secondsNeighbours);
    NeighborTable table = subsetNeighbors(*s.index, s.knn, subset, k, progress);
    return table;
}

// The surface as the passes build it.
struct Surface {
    TriangleAssembly assembly;
    std::vector<float> maxEdge;  // the longest edge a one-vote triangle at each point may have
    std::vector<float> spacing;  // each point's local spacing, from its last pass
    std::vector<std::uint8_t> shared;       // layer 0's border points, which layer 1 shares (step 8)
    std::vector<Eigen::Vector3f> firstNormal;  // their layer-0 normals

    explicit Surface(std::span<const Eigen::Vector3f> points)
        : assembly(points, std::vector<Eigen::Vector3f>(points.size(), Eigen::Vector3f::UnitZ())),
          maxEdge(points.size(), 0.f), spacing(points.size(), 0.f) {}
};

// Steps 3-6 for the points of `subset`: each point's frame, its ring of Delaunay neighbours
// (where the k neighbours cannot prove it, from a wider search among the pass's points), and
// the triangles the rings agree on.
void triangulatePass(Surface& surface, const Samples& s, std::span<const std::uint32_t> subset, Pass pass,
                     const Eigen::Vector3f& thicknessAxis, const ReconstructionOptions& o,
                     ReconstructionReport& report, const Progress& progress) {
    std::optional<ScopedTimer> timer(std::in_place, report.secondsRings);
    const std::size_t n = s.points.size();
    for (std::size_t i = 0; i < subset.size(); ++i) {
        const std::uint32_t g = subset[i];
        surface.spacing[g] = pass.spacing[i];
        if (!surface.shared.empty() && surface.shared[g]) {
            surface.assembly.setFrameNormal(g, borderFrame(surface.firstNormal[g], pass.normals[i], thicknessAxis));
        } else {
            surface.assembly.setFrameNormal(g, pass.normals[i]);
            surface.maxEdge[g] = o.mu * pass.spacing[i];
        }
    }
    std::vector<std::uint32_t> localOf;
    if (subset.size() != n) {
        localOf.assign(n, UINT32_MAX);
        for (std::size_t i = 0; i < subset.size(); ++i) localOf[subset[i]] = static_cast<std::uint32_t>(i);
    }
    const MoreCandidates more = [&](std::size_t i, float radius, std::vector<Neighbor>& out) {
        thread_local std::vector<Neighbor> found;
        const std::uint32_t g = subset[i];
        s.index->radius(s.points[g], radius, found);
        out.clear();
        for (const Neighbor& f : found) {
            if (f.index == g) continue;
            const std::uint32_t local = localOf.empty() ? f.index : localOf[f.index];
            if (local != UINT32_MAX) out.push_back({local, f.squaredDistance});
            // A ring of more candidates is no sample of a surface (a stray whose own spacing
            // spans the tool): the nearest are enough to give it its few faces.
            if (out.size() == kMaxWidenedCandidates) break;
        }
    };
    std::size_t widened = 0;
    const LocalDelaunayOptions ringOptions{.mu = o.mu, .maxSectorDegrees = o.maxSectorDegrees};
    const LocalRings rings =
        computeLocalRings(pass.points, pass.normals, pass.knn, pass.spacing, ringOptions, progress, &more, &widened);
    report.widenedRings += widened;
    std::vector<Eigen::Vector3f>().swap(pass.points);
    pass.knn = NeighborTable{};
    timer.emplace(report.secondsAssembly);  // the rings' time is added, the assembly's starts
    surface.assembly.addPass(rings, subset, surface.maxEdge, surface.shared);
}

// Step 8: layer 0's border points join layer 1. Where its rings left many small gaps
// (irregular samples: thousands), they are closed first, or every point around one would join
// the other layer as a border point. A scan's layer has its margin for a border, a few in a
// thousand of its points; the closing's pass over all faces is then left to the end. Returns
// layer 1's points with the border's.
std::vector<std::uint32_t> joinBorder(Surface& surface, std::span<const std::uint32_t> first,
                                      std::span<const std::uint32_t> second, std::size_t n,
                                      const ReconstructionOptions& o, ReconstructionReport& report) {
    std::vector<std::uint32_t> border = surface.assembly.borderVertices();
    if (border.size() * kBorderShareToClose > first.size()) {
        const ScopedTimer timer(report.secondsGaps);
        report.closedGaps += surface.assembly.closeSmallLoops(o.closeLoopsUpTo);
        border = surface.assembly.borderVertices();
    }
    report.sharedBorderPoints = border.size();
    surface.shared.assign(n, 0);
    surface.firstNormal.assign(n, Eigen::Vector3f::Zero());
    for (std::uint32_t b : border) {
        surface.shared[b] = 1;
        surface.firstNormal[b] = surface.assembly.frameNormal(b);
    }
    std::vector<std::uint32_t> joined(second.begin(), second.end());
    joined.insert(joined.end(), border.begin(), border.end());
    std::sort(joined.begin(), joined.end());
    return joined;
}

// The gaps that disagreeing rings left, closed where they are small or narrow (and along the
// seam of two layers); the faces come out consistently oriented.
std::vector<Triangle> closeRemainingGaps(Surface& surface, const ReconstructionOptions& o,
                                         ReconstructionReport& report) {
    {
        const ScopedTimer timer(report.secondsGaps);
        report.closedGaps += surface.assembly.closeSmallLoops(o.closeLoopsUpTo, o.closeSeamLoopsUpTo, surface.shared);
    }
    const TriangleAssembly::Counts& c = surface.assembly.counts();
    report.byThree = c.byThree;
    report.byTwo = c.byTwo;
    report.byOne = c.byOne;
    report.openGapsTooLong = c.loopsTooLong;
    report.openGapsNotSimple = c.loopsNotSimple;
    report.openGapsNotFitting = c.loopsNotFitting;
    return surface.assembly.takeTriangles();
}

// Every sample on the surface: islands go, and the points on no triangle are put in.
void completeSurface(const Samples& s, const Surface& surface, std::vector<Triangle>& faces,
                     ReconstructionReport& report) {
    const ScopedTimer timer(report.secondsInsertion);
    report.islandFaces = dropIslands(faces, s.points.size());
    const PointInsertionReport inserted = insertLeftOutPoints(s.points, *s.index, surface.spacing, faces);
    report.insertedPoints = inserted.intoFaces + inserted.intoEdges;
    report.pointsOnNoTriangle = inserted.tooFar + inserted.noRoom;
    report.tooFar = inserted.tooFar;
    report.noRoom = inserted.noRoom;
}

// Orientation, still in Morton order where the faces' corners are close in memory: the
// assembly made the faces consistent; each part is turned outward (towards the heads where
// known), and the vertex normals follow. Then back to the cloud's own order: vertex i is point
// i (less the merged duplicates and the outliers).
IndexedMesh inCloudOrder(const PointCloud& cloud, const Samples& s, std::vector<Triangle> faces,
                         ReconstructionReport& report) {
    const std::size_t n = s.points.size();
    std::vector<std::uint32_t> original = s.originals();
    std::vector<Eigen::Vector3f> normals;
    {
        const ScopedTimer timer(report.secondsOrientation);
        std::vector<Eigen::Vector3f> reference;
        if (cloud.hasHeads() &&
            std::none_of(cloud.heads().begin(), cloud.heads().end(), [](Head h) { return h == Head::Unknown; })) {
            reference.resize(n);
            for (std::size_t i = 0; i < n; ++i) reference[i] = headViewDirection(cloud.head(original[i]));
        }
        orientOutward(s.points, faces, reference);
        normals = vertexNormals(s.points, faces);
    }
    IndexedMesh mesh;
    if (s.kept.size() != cloud.size()) {
        std::vector<std::uint32_t> sortedOriginal = original;
        std::sort(sortedOriginal.begin(), sortedOriginal.end());
        std::vector<std::uint32_t> compact(cloud.size(), UINT32_MAX);
        for (std::uint32_t j = 0; j < sortedOriginal.size(); ++j) compact[sortedOriginal[j]] = j;
        for (auto& v : original) v = compact[v];
        mesh.vertices = cloud.select(sortedOriginal);
    } else {
        mesh.vertices = cloud.clone();
    }
    for (Triangle& tri : faces)
        for (std::uint32_t& v : tri) v = original[v];
    mesh.triangles = std::move(faces);
    mesh.vertices.enableNormals();
    for (std::size_t i = 0; i < n; ++i) mesh.vertices.setNormal(original[i], normals[i]);
    return mesh;
}

}  // namespace

IndexedMesh reconstruct(const PointCloud& cloud, const ReconstructionOptions& o, ReconstructionReport* reportOut,
                        const Progress& progress) {
    const Stopwatch total;
    ReconstructionReport report;
    report.inputPoints = cloud.size();
    if (cloud.size() < 3)
        throw InvalidArgument("reconstruction needs at least 3 points, the cloud has " + std::to_string(cloud.size()));
    if (o.k < 4) throw InvalidArgument("reconstruction needs k >= 4 neighbours");
    if (!(o.mu > 1.f)) throw InvalidArgument("reconstruction needs mu > 1");

    Samples s = findNeighbours(cloud, o, report, progress.sub(0.0, 0.1));
    const std::size_t n = s.points.size();
    if (n < 3) throw InvalidArgument("reconstruction needs at least 3 distinct points");
    progress.throwIfCancelled();
    const LayerSplit split = decideLayers(s.points, o, report);
    if (report.layersUsed) {
        // The layers' rows are filtered from step 1's table, which keeps its neighbours but not
        // their distances from here on: subsetNeighbors measures the few it takes again, and the
        // 4 bytes a neighbour are freed before the layers' own tables need fresh memory.
        decltype(s.knn.squaredDistance)().swap(s.knn.squaredDistance);
    }

    Surface surface(s.points);
    surface.assembly.setNarrowGapLimit(o.closeNarrowLoopsUpTo);
    if (!report.layersUsed) {
        std::vector<std::uint32_t> all(n);
        std::iota(all.begin(), all.end(), 0u);
        Pass pass = preparePass(s.points, all, std::move(s.knn), o.k, report);
        progress.throwIfCancelled();
        triangulatePass(surface, s, all, std::move(pass), split.thicknessAxis, o, report, progress.sub(0.4, 0.85));
    } else {
        std::vector<std::uint32_t> layer[2];
        for (std::uint32_t i = 0; i < n; ++i) layer[split.layer[i]].push_back(i);
        report.layerPoints[0] = layer[0].size();
        report.layerPoints[1] = layer[1].size();
        // Step 7: triangulate one layer.
        Pass first = preparePass(s.points, layer[0],
                                 layerNeighbours(s, layer[0], o.k, report, progress.sub(0.15, 0.2)), o.k, report);
        triangulatePass(surface, s, layer[0], std::move(first), split.thicknessAxis, o, report, progress.sub(0.2, 0.5));
        progress.throwIfCancelled();
        // Step 8: its border points join the other layer.
        const std::vector<std::uint32_t> second = joinBorder(surface, layer[0], layer[1], n, o, report);
        // Step 9: triangulate it and complete the surface.
        NeighborTable secondKnn = layerNeighbours(s, second, o.k, report, progress.sub(0.5, 0.55));
        s.knn = NeighborTable{};
        triangulatePass(surface, s, second, preparePass(s.points, second, std::move(secondKnn), o.k, report),
                        split.thicknessAxis, o, report, progress.sub(0.55, 0.85));
    }
    progress.throwIfCancelled();
    std::vector<Triangle> faces = closeRemainingGaps(surface, o, report);
    if (faces.empty())
        throw InvalidArgument("reconstruction found no surface in " + std::to_string(n) +
                              " points: they are collinear, too few, or too unevenly spaced for mu = " +
                              std::to_string(o.mu));
    completeSurface(s, surface, faces, report);
    s.index.reset();
    IndexedMesh mesh = inCloudOrder(cloud, s, std::move(faces), report);
    report.triangles = mesh.triangles.size();
    report.secondsTotal = total.seconds();
    progress.report(1.0, "reconstruction");
    if (reportOut) *reportOut = report;
    return mesh;
}

}  // namespace lithoscan::recon
