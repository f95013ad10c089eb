#include "synthetic/surface_samples.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "base/error.h"
#include "synthetic/random.h"

namespace lithoscan::synth {
namespace {

Eigen::Vector3d vertex(const IndexedMesh& m, std::uint32_t v) { return m.vertices.position(v).cast<double>(); }

struct Extent {
    Eigen::Vector3d lo, hi;
    int longest = 0;
};

Extent extentOf(const IndexedMesh& m) {
    Extent e{Eigen::Vector3d::Constant(1e300), Eigen::Vector3d::Constant(-1e300)};
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
        const Eigen::Vector3d p = vertex(m, static_cast<std::uint32_t>(i));
        e.lo = e.lo.cwiseMin(p);
        e.hi = e.hi.cwiseMax(p);
    }
    (e.hi - e.lo).maxCoeff(&e.longest);
    return e;
}

}  // namespace

SampledCloud sampleRandom(const IndexedMesh& mesh, const RandomSampleOptions& o) {
    if (mesh.triangles.empty()) throw InvalidArgument("random sampling needs a mesh with faces");
    if (o.count == 0) throw InvalidArgument("random sampling needs a point count above 0");
    if (!(o.densityRatio >= 1.0)) throw InvalidArgument("the density ratio must be at least 1");
    const std::size_t faces = mesh.triangles.size();
    std::vector<double> cumulative(faces);
    std::vector<Eigen::Vector3d> normal(faces);
    double area = 0;
    for (std::size_t f = 0; f < faces; ++f) {
        const auto& t = mesh.triangles[f];
        const Eigen::Vector3d c = (vertex(mesh, t[1]) - vertex(mesh, t[0])).cross(vertex(mesh, t[2]) - vertex(mesh, t[0]));
        area += 0.5 * c.norm();
        cumulative[f] = area;
        normal[f] = c.norm() > 0 ? Eigen::Vector3d(c.normalized()) : Eigen::Vector3d::Zero();
    }
    const Extent box = extentOf(mesh);
    const double length = std::max(1e-12, box.hi[box.longest] - box.lo[box.longest]);
    // Density exp(g t) along the longest axis (t in [0, 1]), by rejection: a candidate is kept
    // with probability exp(g (t - 1)). The mean density fixes the noise's spacing unit.
    const double g = std::log(o.densityRatio);
    Rng rng(deriveSeed(o.seed, 17));
    SampledCloud out;
    out.cloud.reserve(o.count + o.outliers);
    out.cloud.enableNormals();
    out.sourceFace.reserve(o.count + o.outliers);
    std::vector<double> tOf;
    tOf.reserve(o.count);
    while (out.cloud.size() < o.count) {
        const double r = rng.uniform() * area;
        const std::size_t f = std::min<std::size_t>(
            faces - 1, static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin()));
        double a = rng.uniform(), b = rng.uniform();
        if (a + b > 1) {
            a = 1 - a;
            b = 1 - b;
        }
        const auto& t = mesh.triangles[f];
        const Eigen::Vector3d p0 = vertex(mesh, t[0]);
        const Eigen::Vector3d p = p0 + a * (vertex(mesh, t[1]) - p0) + b * (vertex(mesh, t[2]) - p0);
        const double along = (p[box.longest] - box.lo[box.longest]) / length;
        if (g > 0 && rng.uniform() >= std::exp(g * (along - 1))) continue;
        out.cloud.addPoint(p.cast<float>(), normal[f].cast<float>());
        out.sourceFace.push_back(static_cast<std::uint32_t>(f));
        tOf.push_back(along);
    }
    if (o.noiseOfSpacing > 0) {
        // Density at t is count * exp(g t) / integral over the surface; the area at each t is
        // not uniform, so take the mean density in each of 64 bins of t from the samples.
        constexpr int kBins = 64;
        std::vector<double> binArea(kBins, 0.0), binCount(kBins, 0.0);
        for (std::size_t f = 0; f < faces; ++f) {
            const auto& t = mesh.triangles[f];
            const double c = ((vertex(mesh, t[0]) + vertex(mesh, t[1]) + vertex(mesh, t[2])) / 3.0)[box.longest];
            const int bin = std::clamp(static_cast<int>((c - box.lo[box.longest]) / length * kBins), 0, kBins - 1);
            binArea[bin] += cumulative[f] - (f ? cumulative[f - 1] : 0.0);
        }
        for (double t : tOf) binCount[std::clamp(static_cast<int>(t * kBins), 0, kBins - 1)] += 1;
        for (std::size_t i = 0; i < out.cloud.size(); ++i) {
            const int bin = std::clamp(static_cast<int>(tOf[i] * kBins), 0, kBins - 1);
            const double density = binArea[bin] > 0 ? binCount[bin] / binArea[bin] : o.count / area;
            const double spacing = 0.5 / std::sqrt(std::max(density, 1e-30));
            const Eigen::Vector3f n = out.cloud.normal(i);
            out.cloud.setPosition(i, out.cloud.position(i) + n * static_cast<float>(o.noiseOfSpacing * spacing * rng.normal()));
        }
    }
    const Eigen::Vector3d grow = 0.2 * (box.hi - box.lo);
    for (std::size_t i = 0; i < o.outliers; ++i) {
        Eigen::Vector3d p;
        for (int k = 0; k < 3; ++k) p[k] = rng.uniform(box.lo[k] - grow[k], box.hi[k] + grow[k]);
        out.cloud.addPoint(p.cast<float>(), Eigen::Vector3f::Zero());
        out.sourceFace.push_back(UINT32_MAX);
    }
    return out;
}

SampledCloud sampleRows(const IndexedMesh& mesh, const RowSampleOptions& o) {
    if (mesh.triangles.empty()) throw InvalidArgument("row sampling needs a mesh with faces");
    if (!(o.rowSpacing > 0) || !(o.pointSpacing > 0)) throw InvalidArgument("row sampling needs positive spacings");
    const Eigen::Vector3d across = o.across.normalized();
    Eigen::Vector3d along = o.along - o.along.dot(across) * across;
    if (along.norm() < 1e-9) throw InvalidArgument("the rows' direction must not be the direction they step in");
    along.normalize();
    Rng rng(deriveSeed(o.seed, 23));
    SampledCloud out;
    out.cloud.enableNormals();
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        const auto& t = mesh.triangles[f];
        const Eigen::Vector3d p[3] = {vertex(mesh, t[0]), vertex(mesh, t[1]), vertex(mesh, t[2])};
        const Eigen::Vector3d c = (p[1] - p[0]).cross(p[2] - p[0]);
        if (c.norm() <= 0) continue;
        const Eigen::Vector3d n = c.normalized();
        double h[3];
        for (int k = 0; k < 3; ++k) h[k] = p[k].dot(across) / o.rowSpacing;
        const double hlo = std::min({h[0], h[1], h[2]}), hhi = std::max({h[0], h[1], h[2]});
        // Rows owned by this face: plane index r with hlo <= r < hhi (half-open, so that a row
        // through a shared edge is taken once).
        for (double r = std::ceil(hlo); r < hhi; r += 1.0) {
            // The cut segment: the two edge crossings of plane h = r.
            Eigen::Vector3d ends[2];
            int found = 0;
            for (int k = 0; k < 3 && found < 2; ++k) {
                const int l = (k + 1) % 3;
                const double a = h[k] - r, b = h[l] - r;
                if ((a < 0) == (b < 0)) continue;  // both below, or both on or above
                const double s = a / (a - b);
                ends[found++] = p[k] + s * (p[l] - p[k]);
            }
            if (found < 2) continue;
            double u0 = ends[0].dot(along) / o.pointSpacing, u1 = ends[1].dot(along) / o.pointSpacing;
            if (u0 > u1) {
                std::swap(u0, u1);
                std::swap(ends[0], ends[1]);
            }
            if (u1 - u0 <= 0) continue;
            for (double u = std::ceil(u0); u < u1; u += 1.0) {
                const double s = (u - u0) / (u1 - u0);
                Eigen::Vector3d q = ends[0] + s * (ends[1] - ends[0]);
                if (o.noise > 0) q += n * (o.noise * rng.normal());
                out.cloud.addPoint(q.cast<float>(), n.cast<float>());
                out.sourceFace.push_back(static_cast<std::uint32_t>(f));
            }
        }
    }
    return out;
}

}  // namespace lithoscan::synth
