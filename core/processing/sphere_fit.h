// Robust sphere fitting for the head calibration (issue 6): RANSAC (Fischler and Bolles 1981)
// over spheres through four sampled points, then least squares on the inliers: an algebraic
// fit (linear in centre and radius) started by the consensus set, refined by Gauss-Newton on the
// geometric distance | |p - c| - r |, with the radius free or fixed to the artifact's known one.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace lithoscan::proc {

struct Sphere {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0;
};

struct SphereFitOptions {
    double inlierDistance = 0.1;   // mm from the surface
    int iterations = 400;          // RANSAC samples
    double fixedRadius = 0;        // > 0: the radius is known (a calibration sphere's)
    double radiusTolerance = 0.1;  // with a fixed radius: candidates within this fraction of it
    std::uint64_t seed = 1;
};

struct SphereFit {
    Sphere sphere;
    std::vector<std::uint32_t> inliers;  // indices into the points, increasing
    double rms = 0;                      // mm, over the inliers
    bool ok = false;
};

// The sphere through four points; empty when they are (nearly) coplanar.
std::optional<Sphere> sphereThrough(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                    const Eigen::Vector3d& d);

// Least squares over all the points (algebraic start, geometric refinement); `fixedRadius` > 0
// keeps the radius. Empty for fewer than four points or a degenerate configuration.
std::optional<Sphere> fitSphereLeastSquares(std::span<const Eigen::Vector3d> points, double fixedRadius = 0,
                                            const std::optional<Sphere>& start = {});

// RANSAC, then least squares on the consensus set and a final inlier pass. Deterministic in
// options.seed. ok is false when no sphere gathers at least eight inliers.
SphereFit fitSphereRansac(std::span<const Eigen::Vector3d> points, const SphereFitOptions& options = {});

}  // namespace lithoscan::proc
