#include "mesh/surface_distance.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "geometry/knn_index.h"

namespace lithoscan {
namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3f closestOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                  const Eigen::Vector3f& c) {
    const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
    const float d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Eigen::Vector3f bp = p - b;
    const float d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
    const Eigen::Vector3f cp = p - c;
    const float d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const float denom = 1.f / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

constexpr std::size_t kNearestVertices = 8;

}  // namespace

SurfaceDistance::SurfaceDistance(const IndexedMesh& reference)
    : reference_(&reference), vertexIndex_(std::make_unique<KnnIndex>(reference.vertices)) {
    const std::size_t nv = reference.vertices.size();
    faceStart_.assign(nv + 1, 0);
    for (const Triangle& t : reference.triangles)
        for (std::uint32_t v : t) ++faceStart_[v + 1];
    for (std::size_t v = 0; v < nv; ++v) faceStart_[v + 1] += faceStart_[v];
    faceList_.resize(faceStart_[nv]);
    std::vector<std::uint32_t> fill(faceStart_.begin(), faceStart_.end() - 1);
    for (std::uint32_t f = 0; f < reference.triangles.size(); ++f)
        for (std::uint32_t v : reference.triangles[f]) faceList_[fill[v]++] = f;
}

SurfaceDistance::~SurfaceDistance() = default;
SurfaceDistance::SurfaceDistance(SurfaceDistance&&) noexcept = default;
SurfaceDistance& SurfaceDistance::operator=(SurfaceDistance&&) noexcept = default;

template <class Visit>
void SurfaceDistance::forEachCandidate(const Eigen::Vector3f& p, Visit&& visit) const {
    thread_local std::vector<Neighbor> near;
    vertexIndex_->knn(p, kNearestVertices, near);
    const PointCloud& v = reference_->vertices;
    for (const Neighbor& n : near)
        for (std::uint32_t k = faceStart_[n.index]; k < faceStart_[n.index + 1]; ++k) {
            const std::uint32_t f = faceList_[k];
            const Triangle& t = reference_->triangles[f];
            visit((closestOnTriangle(p, v.position(t[0]), v.position(t[1]), v.position(t[2])) - p).norm(), f);
        }
}

SurfaceDistance::Closest SurfaceDistance::closest(const Eigen::Vector3f& p) const {
    Closest best{std::numeric_limits<float>::infinity(), UINT32_MAX};
    forEachCandidate(p, [&](float d, std::uint32_t f) {
        if (d < best.distance) best = {d, f};
    });
    return best;
}

void SurfaceDistance::nearFaces(const Eigen::Vector3f& p, float slack, std::vector<std::uint32_t>& out) const {
    thread_local std::vector<std::pair<float, std::uint32_t>> hits;
    hits.clear();
    out.clear();
    float best = std::numeric_limits<float>::infinity();
    forEachCandidate(p, [&](float d, std::uint32_t f) {
        hits.emplace_back(d, f);
        best = std::min(best, d);
    });
    for (const auto& [d, f] : hits)
        if (d <= best + slack && std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
}

SurfaceComparison compareWithReference(const IndexedMesh& mesh, const SurfaceDistance& ref, float edgeSlack) {
    SurfaceComparison out;
    const PointCloud& v = mesh.vertices;
    const std::size_t nv = v.size(), nf = mesh.triangles.size();
    std::vector<float> distance(nv + nf);
    std::vector<std::uint8_t> wrong(nf, 0);
    const IndexedMesh& r = ref.reference();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv + nf, 1024), [&](const auto& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
            if (i < nv) {
                distance[i] = ref.closest(v.position(i)).distance;
                continue;
            }
            const Triangle& t = mesh.triangles[i - nv];
            const Eigen::Vector3f a = v.position(t[0]), b = v.position(t[1]), c = v.position(t[2]);
            const Eigen::Vector3f centre = (a + b + c) / 3.f;
            distance[i] = ref.closest(centre).distance;
            thread_local std::vector<std::uint32_t> faces;
            ref.nearFaces(centre, edgeSlack, faces);
            const Eigen::Vector3f n = (b - a).cross(c - a);
            bool agreesWithAny = false;
            for (std::uint32_t f : faces) {
                const Triangle& g = r.triangles[f];
                const Eigen::Vector3f gn = (r.vertices.position(g[1]) - r.vertices.position(g[0]))
                                               .cross(r.vertices.position(g[2]) - r.vertices.position(g[0]));
                if (n.dot(gn) >= 0.f) agreesWithAny = true;
            }
            wrong[i - nv] = agreesWithAny ? 0 : 1;
        }
    });
    out.measuredPoints = distance.size();
    out.wrongTriangles = static_cast<std::size_t>(std::count(wrong.begin(), wrong.end(), 1));
    if (distance.empty()) return out;
    std::sort(distance.begin(), distance.end());
    auto at = [&](double q) { return distance[std::min(distance.size() - 1, static_cast<std::size_t>(q * distance.size()))]; };
    out.medianDistance = at(0.5);
    out.p95Distance = at(0.95);
    out.maxDistance = distance.back();
    return out;
}

}  // namespace lithoscan
