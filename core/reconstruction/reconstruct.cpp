// The reconstruction pipeline of reconstruction.h: neighbours, normals, layers, rings,
// triangles, gap closing and orientation, with the time of each stage.
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>

#include <Eigen/Eigenvalues>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "base/stopwatch.h"
#include "geometry/normals.h"
#include "geometry/spatial_order.h"
#include "mesh/orientation.h"
#include "reconstruction/point_insertion.h"
#include "reconstruction/reconstruction.h"
#include "reconstruction/triangle_assembly.h"

namespace lithoscan {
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

struct Pass {
    std::vector<Eigen::Vector3f> points, normals;
    NeighborTable knn;
    std::vector<float> spacing;
};

// Unsigned PCA normals and local spacing of a subset of the points, whose neighbours (in the
// subset's own indices) are given.
Pass preparePass(std::span<const Eigen::Vector3f> all, std::span<const std::uint32_t> subset, NeighborTable knn,
                 std::size_t k) {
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

}  // namespace

IndexedMesh reconstruct(const PointCloud& cloud, const ReconstructionOptions& o, const Progress& progress,
                        ReconstructionReport* reportOut) {
    const Stopwatch total;
    ReconstructionReport report;
    report.inputPoints = cloud.size();
    if (cloud.size() < 3)
        throw InvalidArgument("reconstruction needs at least 3 points, the cloud has " + std::to_string(cloud.size()));
    if (o.k < 4) throw InvalidArgument("reconstruction needs k >= 4 neighbours");
    if (!(o.mu > 1.f)) throw InvalidArgument("reconstruction needs mu > 1");

    // Step 1 on the whole cloud, then merge duplicates (scanners repeat points where heads
    // overlap; a duplicate has no tangent-plane direction and no Delaunay cell).
    Stopwatch t;
    // Work in Morton (Z-curve) order: neighbours in space become neighbours in memory, which
    // the k-d tree queries and every per-point loop after them feel (scanners and samplers
    // deliver points in no such order).
    const std::vector<std::uint32_t> order = mortonOrder(cloud);
    std::vector<Eigen::Vector3f> input(cloud.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cloud.size(), 65536), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) input[i] = cloud.position(order[i]);
    });
    // Step 1 once for the whole cloud: the duplicates and the mean spacing come from it, and so
    // do the neighbours of every pass (a layer's rows are filtered from it, subsetNeighbors).
    auto built = indexWithNeighbors(input, o.k, progress.sub(0.0, 0.1));
    std::optional<KnnIndex> index(std::move(built.first));
    NeighborTable knn = std::move(built.second);
    const float tolerance = o.duplicateTolerance * static_cast<float>(meanSpacing(knn));
    // Outliers: a point whose rank spacing is several times its neighbours' lies off the
    // surface they sample (a stray reflection, dust on the glass). Its sphere of influence would
    // reach across the tool, so it is left out of the mesh like a duplicate.
    const std::vector<float> rank = rankSpacing(knn);
    enum : std::uint8_t { kKept, kDuplicate, kOutlier };
    std::vector<std::uint8_t> verdict(input.size());
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, static_cast<std::uint32_t>(input.size()), 16384),
                      [&](const auto& r) {
                          for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
                              bool duplicate = false;
                              const auto nb = knn.neighbors(i);
                              const auto d2 = knn.squaredDistances(i);
                              for (std::size_t j = 0; j < nb.size() && d2[j] <= tolerance * tolerance; ++j)
                                  if (nb[j] < i) duplicate = true;
                              verdict[i] = duplicate                                         ? kDuplicate
                                           : isOutlier(i, input, rank, knn, o.outlierFactor) ? kOutlier
                                                                                             : kKept;
                          }
                      });
    std::vector<std::uint32_t> kept;
    kept.reserve(input.size());
    for (std::uint32_t i = 0; i < input.size(); ++i) {
        if (verdict[i] == kKept) kept.push_back(i);
        report.duplicatePoints += verdict[i] == kDuplicate;
        report.outlierPoints += verdict[i] == kOutlier;
    }
    std::vector<Eigen::Vector3f> pts;
    if (kept.size() != input.size()) {
        // Rare (scanners' overlaps are merged before this): search again without them.
        pts.resize(kept.size());
        for (std::size_t i = 0; i < kept.size(); ++i) pts[i] = input[kept[i]];
        index.emplace(std::span<const Eigen::Vector3f>(pts));
        knn = index->allNeighbors(o.k);
    } else {
        pts = std::move(input);
    }
    report.meanSpacing = meanRankSpacing(knn);
    report.usedPoints = pts.size();
    const std::size_t n = pts.size();
    if (n < 3) throw InvalidArgument("reconstruction needs at least 3 distinct points");
    report.secondsNeighbours = t.seconds();
    progress.throwIfCancelled();

    // Layers (section IV steps 1-6) and the decision whether to use them.
    t.restart();
    bool useLayers = false;
    LayerSplit split;
    if (o.layers != LayerMode::Off) {
        split = splitIntoLayers(pts, static_cast<float>(report.meanSpacing), o.slicing);
        report.medianMarginAngleDegrees = split.medianEndAngleDegrees;
        report.sharpMarginFraction = split.sharpEndsFraction();
        useLayers = o.layers == LayerMode::On || needsLayers(split, o.slicing);
    }
    report.layersUsed = useLayers;
    if (useLayers) {
        // The layers' rows are filtered from step 1's table, which keeps its neighbours but not
        // their distances from here on: subsetNeighbors measures the few it takes again, and the
        // 4 bytes a neighbour are freed before the layers' own tables need fresh memory.
        decltype(knn.squaredDistance)().swap(knn.squaredDistance);
    }
    report.secondsLayers = t.seconds();

    TriangleAssembly assembly(pts, std::vector<Eigen::Vector3f>(n, Eigen::Vector3f::UnitZ()));
    assembly.setNarrowGapLimit(o.closeNarrowLoopsUpTo);
    std::vector<float> maxEdge(n, 0.f);
    std::vector<float> spacingOf(n, 0.f);  // each point's local spacing, from its last pass
    const LocalDelaunayOptions ringOptions{.mu = o.mu, .maxSectorDegrees = o.maxSectorDegrees};
    std::vector<std::uint8_t> shared;
    std::vector<Eigen::Vector3f> firstNormal;  // layer-0 normals of the shared border points
    auto runPass = [&](std::span<const std::uint32_t> subset, Pass pass, const Progress& p) {
        std::optional<ScopedTimer> timer(std::in_place, report.secondsRings);
        for (std::size_t i = 0; i < subset.size(); ++i) {
            const std::uint32_t g = subset[i];
            spacingOf[g] = pass.spacing[i];
            if (!shared.empty() && shared[g]) {
                assembly.setFrameNormal(g, borderFrame(firstNormal[g], pass.normals[i], split.thicknessAxis));
            } else {
                assembly.setFrameNormal(g, pass.normals[i]);
                maxEdge[g] = o.mu * pass.spacing[i];
            }
        }
        // Wider searches for the rings that k neighbours cannot prove, among the pass's points.
        std::vector<std::uint32_t> localOf;
        if (subset.size() != n) {
            localOf.assign(n, UINT32_MAX);
            for (std::size_t i = 0; i < subset.size(); ++i) localOf[subset[i]] = static_cast<std::uint32_t>(i);
        }
        const MoreCandidates more = [&](std::size_t i, float radius, std::vector<Neighbor>& out) {
            thread_local std::vector<Neighbor> found;
            const std::uint32_t g = subset[i];
            index->radius(pts[g], radius, found);
            out.clear();
            for (const Neighbor& f : found) {
                if (f.index == g) continue;
                const std::uint32_t local = localOf.empty() ? f.index : localOf[f.index];
                if (local != UINT32_MAX) out.push_back({local, f.squaredDistance});
                // A ring of more candidates is no sample of a surface (a stray whose own
                // spacing spans the tool): the nearest are enough to give it its few faces.
                if (out.size() == kMaxWidenedCandidates) break;
            }
        };
        std::size_t widened = 0;
        const LocalRings rings =
            computeLocalRings(pass.points, pass.normals, pass.knn, pass.spacing, ringOptions, p, &more, &widened);
        report.widenedRings += widened;
        std::vector<Eigen::Vector3f>().swap(pass.points);
        pass.knn = NeighborTable{};
        timer.emplace(report.secondsAssembly);  // the rings' time is added, the assembly's starts
        assembly.addPass(rings, subset, maxEdge, shared);
    };
    auto timedPrepare = [&](std::span<const std::uint32_t> subset, NeighborTable subsetKnn) {
        const ScopedTimer timer(report.secondsNormals);
        Pass pass = preparePass(pts, subset, std::move(subsetKnn), o.k);
        return pass;
    };
    // A layer's neighbours among its own points, from step 1's table.
    auto layerNeighbours = [&](std::span<const std::uint32_t> subset, const Progress& p) {
        const ScopedTimer timer(report.secondsNeighbours);
        NeighborTable table = subsetNeighbors(*index, knn, subset, o.k, p);
        return table;
    };

    if (!useLayers) {
        std::vector<std::uint32_t> all(n);
        std::iota(all.begin(), all.end(), 0u);
        Pass pass = timedPrepare(all, std::move(knn));
        progress.throwIfCancelled();
        runPass(all, std::move(pass), progress.sub(0.4, 0.85));
    } else {
        std::vector<std::uint32_t> layer[2];
        for (std::uint32_t i = 0; i < n; ++i) layer[split.layer[i]].push_back(i);
        report.layerPoints[0] = layer[0].size();
        report.layerPoints[1] = layer[1].size();
        // Step 7: triangulate one layer.
        runPass(layer[0], timedPrepare(layer[0], layerNeighbours(layer[0], progress.sub(0.15, 0.2))),
                progress.sub(0.2, 0.5));
        progress.throwIfCancelled();
        // Step 8: its border points join the other layer.
        // Where its rings left many small gaps (irregular samples: thousands), they are closed
        // first, or every point around one would join the other layer as a border point. A
        // scan's layer has its margin for a border, a few in a thousand of its points; the
        // closing's pass over all faces is then left to the end.
        std::vector<std::uint32_t> border = assembly.borderVertices();
        if (border.size() * kBorderShareToClose > layer[0].size()) {
            const ScopedTimer timer(report.secondsGaps);
            report.closedGaps += assembly.closeSmallLoops(o.closeLoopsUpTo);
            border = assembly.borderVertices();
        }
        report.sharedBorderPoints = border.size();
        shared.assign(n, 0);
        firstNormal.assign(n, Eigen::Vector3f::Zero());
        for (std::uint32_t b : border) {
            shared[b] = 1;
            firstNormal[b] = assembly.frameNormal(b);
        }
        std::vector<std::uint32_t> second = layer[1];
        second.insert(second.end(), border.begin(), border.end());
        std::sort(second.begin(), second.end());
        // Step 9: triangulate it and complete the surface.
        NeighborTable secondKnn = layerNeighbours(second, progress.sub(0.5, 0.55));
        knn = NeighborTable{};
        runPass(second, timedPrepare(second, std::move(secondKnn)), progress.sub(0.55, 0.85));
    }
    progress.throwIfCancelled();
    {
        const ScopedTimer timer(report.secondsGaps);
        report.closedGaps += assembly.closeSmallLoops(o.closeLoopsUpTo, o.closeSeamLoopsUpTo, shared);
    }
    report.byThree = assembly.counts().byThree;
    report.byTwo = assembly.counts().byTwo;
    report.byOne = assembly.counts().byOne;
    report.openGapsTooLong = assembly.counts().loopsTooLong;
    report.openGapsNotSimple = assembly.counts().loopsNotSimple;
    report.openGapsNotFitting = assembly.counts().loopsNotFitting;

    std::vector<Triangle> faces = assembly.takeTriangles();
    if (faces.empty())
        throw InvalidArgument("reconstruction found no surface in " + std::to_string(n) +
                              " points: they are collinear, too few, or too unevenly spaced for mu = " +
                              std::to_string(o.mu));
    // Every sample on the surface: islands go, and the points on no triangle are put in.
    t.restart();
    report.islandFaces = dropIslands(faces, n);
    const PointInsertionReport inserted = insertLeftOutPoints(pts, *index, spacingOf, faces);
    index.reset();
    report.insertedPoints = inserted.intoFaces + inserted.intoEdges;
    report.pointsOnNoTriangle = inserted.tooFar + inserted.noRoom;
    report.tooFar = inserted.tooFar;
    report.noRoom = inserted.noRoom;
    report.secondsInsertion = t.seconds();
    // The cloud's index of each used point.
    std::vector<std::uint32_t> original(kept.size());
    for (std::size_t j = 0; j < kept.size(); ++j) original[j] = order[kept[j]];

    // Orientation, still in Morton order where the faces' corners are close in memory: the
    // assembly made the faces consistent; each part is turned outward (towards the heads
    // where known), and the vertex normals follow.
    t.restart();
    std::vector<Eigen::Vector3f> reference;
    if (cloud.hasHeads() &&
        std::none_of(cloud.heads().begin(), cloud.heads().end(), [](Head h) { return h == Head::Unknown; })) {
        reference.resize(n);
        for (std::size_t i = 0; i < n; ++i) reference[i] = headViewDirection(cloud.head(original[i]));
    }
    orientOutward(pts, faces, reference);
    const std::vector<Eigen::Vector3f> normals = vertexNormals(pts, faces);
    report.secondsOrientation = t.seconds();

    // Back to the cloud's own order: vertex i is point i (less the merged duplicates).
    IndexedMesh mesh;
    if (kept.size() != cloud.size()) {
        std::vector<std::uint32_t> sortedOriginal = original;
        std::sort(sortedOriginal.begin(), sortedOriginal.end());
        std::vector<std::uint32_t> compact(cloud.size(), UINT32_MAX);
        for (std::uint32_t j = 0; j < sortedOriginal.size(); ++j) compact[sortedOriginal[j]] = j;
        for (auto& o2 : original) o2 = compact[o2];
        mesh.vertices = cloud.select(sortedOriginal);
    } else {
        mesh.vertices = cloud.clone();
    }
    for (Triangle& tri : faces)
        for (std::uint32_t& v : tri) v = original[v];
    mesh.triangles = std::move(faces);
    mesh.vertices.enableNormals();
    for (std::size_t i = 0; i < n; ++i) mesh.vertices.setNormal(original[i], normals[i]);
    report.triangles = mesh.triangles.size();
    report.secondsTotal = total.seconds();
    progress.report(1.0, "reconstruction");
    if (reportOut) *reportOut = report;
    return mesh;
}

}  // namespace lithoscan
