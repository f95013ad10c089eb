#include "processing/sphere_fit.h"

#include <cmath>
#include <random>

#include <Eigen/Dense>

namespace lithoscan::proc {

std::optional<Sphere> sphereThrough(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                    const Eigen::Vector3d& d) {
    // |p|^2 - 2 p.c + (|c|^2 - r^2) = 0 for each point: 3 equations from differences to a.
    Eigen::Matrix3d M;
    Eigen::Vector3d rhs;
    const Eigen::Vector3d* q[3] = {&b, &c, &d};
    for (int i = 0; i < 3; ++i) {
        M.row(i) = 2.0 * (*q[i] - a).transpose();
        rhs[i] = q[i]->squaredNorm() - a.squaredNorm();
    }
    const double scale = M.norm();
    if (!(std::abs(M.determinant()) > 1e-9 * scale * scale * scale)) return std::nullopt;
    Sphere s;
    s.centre = M.partialPivLu().solve(rhs);
    s.radius = (a - s.centre).norm();
    return s;
}

std::optional<Sphere> fitSphereLeastSquares(std::span<const Eigen::Vector3d> pts, double fixedRadius,
                                            const std::optional<Sphere>& start) {
    if (pts.size() < 4) return std::nullopt;
    Sphere s;
    if (start) {
        s = *start;
    } else {
        // Algebraic: |p|^2 = 2 p.c + k, k = r^2 - |c|^2, centred on the mean for conditioning.
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (const auto& p : pts) mean += p;
        mean /= static_cast<double>(pts.size());
        Eigen::Matrix4d AtA = Eigen::Matrix4d::Zero();
        Eigen::Vector4d Atb = Eigen::Vector4d::Zero();
        for (const auto& p0 : pts) {
            const Eigen::Vector3d p = p0 - mean;
            const Eigen::Vector4d row(2 * p.x(), 2 * p.y(), 2 * p.z(), 1);
            AtA += row * row.transpose();
            Atb += row * p.squaredNorm();
        }
        const Eigen::Vector4d x = AtA.ldlt().solve(Atb);
        if (!x.allFinite()) return std::nullopt;
        s.centre = x.head<3>() + mean;
        const double r2 = x[3] + x.head<3>().squaredNorm();
        if (!(r2 > 0)) return std::nullopt;
        s.radius = std::sqrt(r2);
    }
    if (fixedRadius > 0) s.radius = fixedRadius;
    // Gauss-Newton on e = |p - c| - r.
    for (int it = 0; it < 50; ++it) {
        Eigen::Matrix4d JtJ = Eigen::Matrix4d::Zero();
        Eigen::Vector4d Jte = Eigen::Vector4d::Zero();
        for (const auto& p : pts) {
            const Eigen::Vector3d d = p - s.centre;
            const double len = d.norm();
            if (len <= 0) continue;
            const Eigen::Vector4d J(-d.x() / len, -d.y() / len, -d.z() / len, -1);
            const double e = len - s.radius;
            JtJ += J * J.transpose();
            Jte += J * e;
        }
        Eigen::Vector4d step;
        if (fixedRadius > 0) {
            step.head<3>() = -JtJ.topLeftCorner<3, 3>().ldlt().solve(Jte.head<3>());
            step[3] = 0;
        } else {
            step = -JtJ.ldlt().solve(Jte);
        }
        if (!step.allFinite()) return std::nullopt;
        s.centre += step.head<3>();
        s.radius += step[3];
        if (step.norm() < 1e-10) break;
    }
    if (!(s.radius > 0) || !s.centre.allFinite()) return std::nullopt;
    return s;
}

SphereFit fitSphereRansac(std::span<const Eigen::Vector3d> pts, const SphereFitOptions& o) {
    SphereFit best;
    if (pts.size() < 8) return best;
    std::mt19937_64 rng(o.seed);
    std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
    auto count = [&](const Sphere& s) {
        std::size_t n = 0;
        for (const auto& p : pts)
            if (std::abs((p - s.centre).norm() - s.radius) < o.inlierDistance) ++n;
        return n;
    };
    std::size_t bestCount = 0;
    Sphere bestSphere;
    for (int it = 0; it < o.iterations; ++it) {
        const auto s = sphereThrough(pts[pick(rng)], pts[pick(rng)], pts[pick(rng)], pts[pick(rng)]);
        if (!s) continue;
        if (o.fixedRadius > 0 && std::abs(s->radius - o.fixedRadius) > o.radiusTolerance * o.fixedRadius) continue;
        Sphere cand = *s;
        if (o.fixedRadius > 0) cand.radius = o.fixedRadius;
        const std::size_t n = count(cand);
        if (n > bestCount) {
            bestCount = n;
            bestSphere = cand;
        }
    }
    if (bestCount < 8) return best;
    // Least squares on the consensus set, then the inliers of the refined sphere, twice.
    Sphere s = bestSphere;
    std::vector<Eigen::Vector3d> in;
    for (int round = 0; round < 3; ++round) {
        in.clear();
        best.inliers.clear();
        for (std::size_t i = 0; i < pts.size(); ++i)
            if (std::abs((pts[i] - s.centre).norm() - s.radius) < o.inlierDistance) {
                in.push_back(pts[i]);
                best.inliers.push_back(static_cast<std::uint32_t>(i));
            }
        const auto r = fitSphereLeastSquares(in, o.fixedRadius, s);
        if (!r) return best;
        s = *r;
    }
    double sum = 0;
    for (const auto& p : in) sum += std::pow((p - s.centre).norm() - s.radius, 2);
    best.sphere = s;
    best.rms = std::sqrt(sum / static_cast<double>(in.size()));
    best.ok = best.inliers.size() >= 8;
    return best;
}

}  // namespace lithoscan::proc
