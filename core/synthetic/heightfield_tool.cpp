#include "synthetic/heightfield_tool.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <tbb/parallel_for.h>

#include "base/error.h"
#include "synthetic/polyline_distance.h"

namespace lithoscan::synth {
namespace {

constexpr double kSharpGain = 15.0 / 8.0;  // g'(0) of the sharp profile
constexpr std::size_t kMinRing = 6;        // fewest vertices of a ring
constexpr int kStepSamples = 64;           // outline positions that judge a ring's 3D spacing

double sharpProfile(double u) {
    if (u >= 1.0) return 1.0;
    const double u2 = u * u;
    return u * (15.0 - 10.0 * u2 + 3.0 * u2 * u2) / 8.0;
}

double roundProfile(double u) {
    if (u >= 1.0) return 1.0;
    return std::sqrt(u * (2.0 - u));
}

// The analytic faces of a design, with the exact distance to one sampling of its margin.
class Surfaces {
public:
    Surfaces(const HeightfieldDesign& design, const Polygon2& margin, double cell)
        : design_(design), distance_(margin, cell, saturation(design)) {
        for (std::size_t k = 0; k < design.scars.size(); ++k) {
            scarsOf_[static_cast<int>(design.scars[k].side)].push_back(k);
        }
    }

    // The margin distance beyond which every profile is at its plateau.
    static double saturation(const HeightfieldDesign& d) {
        double reach = 0.0;
        for (const SideProfile& s : d.sides) {
            reach = std::max(reach, kSharpGain * s.height / std::min(s.slope, s.frontSlope));
            if (s.rounded > 0.0 || s.frontRounded > 0.0) reach = std::max(reach, s.rimRadius);
        }
        return reach * 1.0001 + 1e-9;
    }

    double roundWeight(const Eigen::Vector2d& p, int side) const {
        const SideProfile& s = design_.sides[side];
        const double w = design_.front.weight(p.x());
        return s.rounded + w * (s.frontRounded - s.rounded);
    }

    double scarFactor(const Eigen::Vector2d& p, int side) const {
        double f = 1.0;
        for (std::size_t k : scarsOf_[side]) f = std::min(f, design_.scars[k].sigma(p));
        return f;
    }

    // k + 1 for the scar whose bowl is lowest at p, 0 where no bowl is below 1.
    std::int32_t label(const Eigen::Vector2d& p, int side) const {
        double best = 1.0;
        std::int32_t label = kLabelNone;
        for (std::size_t k : scarsOf_[side]) {
            const double s = design_.scars[k].sigma(p);
            if (s < best) {
                best = s;
                label = static_cast<std::int32_t>(k + 1);
            }
        }
        return label;
    }

    // The face's offset from the mid-surface at p, whose distance to the margin is d.
    double offset(const Eigen::Vector2d& p, int side, double d) const {
        const SideProfile& s = design_.sides[side];
        const double w = design_.front.weight(p.x());
        const double slope = s.slope + w * (s.frontSlope - s.slope);
        const double rounded = s.rounded + w * (s.frontRounded - s.rounded);
        double profile = 0.0;
        if (rounded < 1.0) profile += (1.0 - rounded) * sharpProfile(d * slope / (kSharpGain * s.height));
        if (rounded > 0.0) profile += rounded * roundProfile(d / s.rimRadius);
        return s.height * profile * scarFactor(p, side);
    }

    Eigen::Vector3d point(const Eigen::Vector2d& p, int side) const { return point(p, side, distance_(p)); }
    Eigen::Vector3d point(const Eigen::Vector2d& p, int side, double d) const {
        const double h = offset(p, side, d);
        const Eigen::Vector3d n = design_.mid.normal(p);
        return design_.mid.point(p) + (side == 0 ? h : -h) * n;
    }

    const HeightfieldDesign& design() const { return design_; }

private:
    const HeightfieldDesign& design_;
    PolylineDistance distance_;
    std::array<std::vector<std::size_t>, 2> scarsOf_;
};

struct RingPlan {
    std::vector<double> rho;          // rho[0] = 1 is the margin, decreasing inwards
    std::vector<std::size_t> count;   // vertices per ring
    std::size_t faces = 0;
};

double maxRadius(const Polygon2& margin) {
    double r = 0.0;
    for (const auto& p : margin) r = std::max(r, p.norm());
    return r;
}

// Rings from the margin inwards, each at most `edge` from the previous one in 3D on both faces
// (so a rounded rim gets dense rings) and at most `edge` in 2D where the outline is farthest.
RingPlan planRings(const Surfaces& surfaces, const Polygon2& margin, double edge) {
    const double rMax = maxRadius(margin);
    const double outlineLength = perimeter(margin);
    std::vector<Eigen::Vector2d> probe(kStepSamples);
    for (int k = 0; k < kStepSamples; ++k) probe[k] = pointAtFraction(margin, (k + 0.5) / kStepSamples);

    std::array<std::vector<Eigen::Vector3d>, 2> previous, next;
    for (int side = 0; side < 2; ++side) {
        previous[side].resize(kStepSamples);
        next[side].resize(kStepSamples);
        for (int k = 0; k < kStepSamples; ++k) previous[side][k] = surfaces.design().mid.point(probe[k]);
    }
    RingPlan plan;
    plan.rho.push_back(1.0);
    plan.count.push_back(margin.size());
    double rho = 1.0;
    while (rho * rMax >= 0.75 * edge) {
        double delta = edge / rMax;
        double candidate = rho - delta;
        for (int attempt = 0; attempt < 60; ++attempt) {
            candidate = rho - delta;
            if (candidate <= 0.0) break;
            double step = 0.0;
            for (int side = 0; side < 2; ++side) {
                for (int k = 0; k < kStepSamples; ++k) {
                    next[side][k] = surfaces.point(candidate * probe[k], side);
                    step = std::max(step, (next[side][k] - previous[side][k]).norm());
                }
            }
            if (step <= 1.05 * edge) break;
            delta *= std::clamp(0.9 * edge / step, 0.05, 0.9);
        }
        if (candidate <= 0.0 || candidate * rMax < 0.25 * edge) break;  // the centre is close enough
        rho = candidate;
        previous.swap(next);
        plan.rho.push_back(rho);
        plan.count.push_back(std::max(kMinRing, static_cast<std::size_t>(std::ceil(outlineLength * rho / edge))));
    }
    std::size_t perSide = plan.count.back();  // the fan around the centre
    for (std::size_t i = 0; i + 1 < plan.count.size(); ++i) perSide += plan.count[i] + plan.count[i + 1];
    plan.faces = 2 * perSide;
    return plan;
}

// Triangles between ring A (outer) and ring B (inner), merged by their outline fraction t, each
// counter-clockwise seen from +z. a(j) and b(k) map ring-local indices (any integer, taken
// modulo the ring size) to vertex indices.
template <class IndexA, class IndexB, class Emit>
void stitchRings(std::size_t na, double offA, std::size_t nb, double offB, IndexA a, IndexB b, Emit emit) {
    auto tA = [&](long j) { return (static_cast<double>(j) + offA) / static_cast<double>(na); };
    auto tB = [&](long k) { return (static_cast<double>(k) + offB) / static_cast<double>(nb); };
    const long ena = static_cast<long>(na), enb = static_cast<long>(nb);
    const long k0 = static_cast<long>(std::floor(tA(0) * static_cast<double>(nb) - offB));
    long j = 0, k = k0;
    while (j < ena || k < k0 + enb) {
        const bool advanceA = j < ena && (k >= k0 + enb || tA(j + 1) <= tB(k + 1));
        if (advanceA) {
            emit(a(j), a(j + 1), b(k));
            ++j;
        } else {
            emit(a(j), b(k + 1), b(k));
            ++k;
        }
    }
}

// Distance from p to the dense outline, searched among the segments within `window` of
// segment `seg`: enough for a point a micrometre inside the margin next to that segment. The
// dense outline is what the design means by "the margin" (resolution-independent), so a coarse
// mesh's polygonal tip does not distort the truth.
double localDenseDistance(const Polygon2& dense, std::size_t seg, const Eigen::Vector2d& p) {
    constexpr long kWindow = 32;
    const long n = static_cast<long>(dense.size());
    double best = std::numeric_limits<double>::max();
    for (long k = -kWindow; k <= kWindow; ++k) {
        const auto i = static_cast<std::size_t>(((static_cast<long>(seg) + k) % n + n) % n);
        const Eigen::Vector2d a = dense[i], ab = dense[(i + 1) % dense.size()] - a;
        const double len2 = ab.squaredNorm();
        const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        best = std::min(best, (a + t * ab - p).norm());
    }
    return best;
}

// Ground truth at margin vertex j, which lies on segment `seg` of the dense outline.
EdgeAngleSample edgeSample(const Surfaces& surfaces, const Polygon2& margin, std::size_t j, std::size_t seg) {
    const HeightfieldDesign& design = surfaces.design();
    const Polygon2& dense = design.outline;
    const Eigen::Vector2d& x = margin[j];
    const Eigen::Vector2d tangent = (dense[(seg + 1) % dense.size()] - dense[seg]).normalized();
    const Eigen::Vector2d inward(-tangent.y(), tangent.x());  // left of a counter-clockwise outline
    const Eigen::Vector3d base = design.mid.point(x);
    const Eigen::Vector3d normal = design.mid.normal(x);
    const Eigen::Vector3d tangent3 =
        Eigen::Vector3d(tangent.x(), tangent.y(), design.mid.gradient(x).dot(tangent)).normalized();

    // Each face's direction away from the margin in the plane normal to it. A rounded profile
    // leaves the margin along +-n_M exactly; a sharp one along a straight line, which a
    // one-sided difference 1 micrometre inside resolves to far better than a hundredth of a
    // degree (the profile has no quadratic term at the margin).
    constexpr double kStep = 1e-3;
    std::array<Eigen::Vector3d, 2> dir;
    bool rounded[2];
    for (int side = 0; side < 2; ++side) {
        rounded[side] = surfaces.roundWeight(x, side) > 0.0;
        if (rounded[side]) {
            dir[side] = side == 0 ? normal : Eigen::Vector3d(-normal);
        } else {
            const Eigen::Vector2d inside = x + kStep * inward;
            dir[side] = surfaces.point(inside, side, localDenseDistance(dense, seg, inside)) - base;
        }
        dir[side] -= dir[side].dot(tangent3) * tangent3;
    }
    EdgeAngleSample s;
    s.vertex = static_cast<std::uint32_t>(j);
    s.position = base.cast<float>();
    s.tangent = tangent3.cast<float>();
    if (rounded[0] && rounded[1]) {
        s.angleDeg = 180.0f;
    } else {
        const double angle = std::atan2(dir[0].cross(dir[1]).norm(), dir[0].dot(dir[1]));
        s.angleDeg = static_cast<float>(angle * 180.0 / std::numbers::pi);
    }
    s.sharp = s.angleDeg < 180.0f;
    s.workingEdge = design.working == WorkingEdge::All ||
                    (design.working == WorkingEdge::Front && design.front.weight(x.x()) >= 1.0);
    return s;
}

HeightfieldMesh meshRings(const Surfaces& surfaces, const Polygon2& margin, const RingPlan& plan) {
    const std::size_t n0 = margin.size();
    const std::size_t rings = plan.rho.size();
    // Domain points of the inner rings (1..rings-1) and the centre, shared by both faces.
    std::vector<std::size_t> ringStart(rings + 1, 0);  // into `domain`, for rings >= 1
    std::vector<Eigen::Vector2d> domain;
    for (std::size_t i = 1; i < rings; ++i) {
        ringStart[i] = domain.size();
        const double off = (i % 2) ? 0.5 : 0.0;
        for (std::size_t j = 0; j < plan.count[i]; ++j) {
            const double t = (static_cast<double>(j) + off) / static_cast<double>(plan.count[i]);
            domain.push_back(plan.rho[i] * pointAtFraction(margin, t));
        }
    }
    const std::size_t centre = domain.size();
    domain.emplace_back(0.0, 0.0);
    const std::size_t inner = domain.size();

    HeightfieldMesh out;
    IndexedMesh& mesh = out.mesh;
    mesh.vertices.resize(n0 + 2 * inner);
    for (std::size_t j = 0; j < n0; ++j) {
        mesh.vertices.setPosition(j, surfaces.design().mid.point(margin[j]).cast<float>());
    }
    tbb::parallel_for(std::size_t(0), inner, [&](std::size_t q) {
        for (int side = 0; side < 2; ++side) {
            const Eigen::Vector3d p = surfaces.point(domain[q], side);
            mesh.vertices.setPosition(n0 + static_cast<std::size_t>(side) * inner + q, p.cast<float>());
        }
    });

    // Triangles in the domain (top orientation), as indices into "margin | domain".
    std::vector<Triangle> domainTriangles;
    domainTriangles.reserve(plan.faces / 2);
    auto emit = [&](std::size_t a, std::size_t b, std::size_t c) {
        domainTriangles.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b),
                                   static_cast<std::uint32_t>(c)});
    };
    auto ringIndex = [&](std::size_t ring) {
        return [&, ring](long j) {
            const auto n = static_cast<long>(plan.count[ring]);
            const auto local = static_cast<std::size_t>(((j % n) + n) % n);
            return ring == 0 ? local : n0 + ringStart[ring] + local;
        };
    };
    for (std::size_t i = 0; i + 1 < rings; ++i) {
        stitchRings(plan.count[i], (i % 2) ? 0.5 : 0.0, plan.count[i + 1], ((i + 1) % 2) ? 0.5 : 0.0, ringIndex(i),
                    ringIndex(i + 1), emit);
    }
    {
        const std::size_t last = rings - 1;
        auto ring = ringIndex(last);
        for (std::size_t j = 0; j < plan.count[last]; ++j) {
            emit(ring(static_cast<long>(j)), ring(static_cast<long>(j) + 1), n0 + centre);
        }
    }

    // Both faces: the domain index of a non-margin vertex shifts to its face's block; the
    // bottom face is the mirror image, so its triangles turn the other way.
    const std::size_t m = domainTriangles.size();
    mesh.triangles.resize(2 * m);
    mesh.faceLabels.resize(2 * m);
    auto point2 = [&](std::uint32_t v) { return v < n0 ? margin[v] : domain[v - n0]; };
    tbb::parallel_for(std::size_t(0), m, [&](std::size_t f) {
        const Triangle& t = domainTriangles[f];
        const Eigen::Vector2d c = (point2(t[0]) + point2(t[1]) + point2(t[2])) / 3.0;
        for (int side = 0; side < 2; ++side) {
            Triangle out3;
            for (int k = 0; k < 3; ++k) {
                out3[k] = t[k] < n0 ? t[k] : static_cast<std::uint32_t>(t[k] + static_cast<std::size_t>(side) * inner);
            }
            if (side == 1) std::swap(out3[1], out3[2]);
            mesh.triangles[static_cast<std::size_t>(side) * m + f] = out3;
            mesh.faceLabels[static_cast<std::size_t>(side) * m + f] = surfaces.label(c, side);
        }
    });

    // Margin vertex j sits at arc length j / n0 of the dense outline (resampleByArcLength).
    double denseLength = 0.0;
    const std::vector<double> arc = arcLengths(surfaces.design().outline, &denseLength);
    out.margin.resize(n0);
    tbb::parallel_for(std::size_t(0), n0, [&](std::size_t j) {
        const double s = denseLength * static_cast<double>(j) / static_cast<double>(n0);
        const auto it = std::upper_bound(arc.begin(), arc.end(), s);
        const auto seg = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - arc.begin()) - 1));
        out.margin[j] = edgeSample(surfaces, margin, j, seg);
    });
    return out;
}

}  // namespace

HeightfieldMesh buildHeightfieldTool(const HeightfieldDesign& design, const HeightfieldOptions& options) {
    if (!(options.targetEdge > 0.0)) throw InvalidArgument("heightfield tool: the target edge length must be positive");
    if (design.outline.size() < 3 || !isStarShaped(design.outline, Eigen::Vector2d::Zero())) {
        throw InvalidArgument("heightfield tool: the outline must be star-shaped about the origin");
    }
    for (const SideProfile& s : design.sides) {
        if (!(s.height > 0.0) || !(s.slope > 0.0) || !(s.frontSlope > 0.0) || !(s.rimRadius > 0.0)) {
            throw InvalidArgument("heightfield tool: face heights, slopes and rim radii must be positive");
        }
    }
    const double outlineLength = perimeter(design.outline);
    double edge = options.targetEdge;
    const std::size_t maxFaces = options.maxFaces;
    for (int attempt = 0;; ++attempt) {
        const auto n0 = std::max<std::size_t>(24, static_cast<std::size_t>(std::ceil(outlineLength / edge)));
        const Polygon2 margin = resampleByArcLength(design.outline, n0);
        const double extent = 2.0 * maxRadius(margin);
        const double cell = std::clamp(extent / 80.0, std::max(0.25, edge), 4.0);
        const Surfaces surfaces(design, margin, cell);
        const RingPlan plan = planRings(surfaces, margin, edge);
        if (maxFaces > 0 && plan.faces > maxFaces) {
            if (!options.coarsenToFit) {
                throw InvalidArgument("heightfield tool: an edge of " + std::to_string(edge) + " mm makes " +
                                      std::to_string(plan.faces) + " faces, more than the limit of " +
                                      std::to_string(maxFaces));
            }
            if (attempt < 8) {
                edge *= std::sqrt(static_cast<double>(plan.faces) / static_cast<double>(maxFaces)) * 1.02;
                continue;
            }
        }
        HeightfieldMesh out = meshRings(surfaces, margin, plan);
        out.targetEdge = edge;
        return out;
    }
}

}  // namespace lithoscan::synth
