// Point clouds on analytic shapes whose true normals are known exactly, shared by the tests of
// normals and of reconstruction.
#pragma once

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "geometry/point_cloud.h"

namespace lithoscan::test {

// Points spread evenly over a sphere (Fibonacci lattice); `truth`, when given, gets the true
// outward normals.
inline PointCloud fibonacciSphere(std::size_t n, float radius, std::vector<Eigen::Vector3f>* truth = nullptr) {
    PointCloud c;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (std::size_t i = 0; i < n; ++i) {
        const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
        const double r = std::sqrt(1.0 - z * z);
        const double phi = golden * static_cast<double>(i);
        const Eigen::Vector3f d(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
        c.addPoint(radius * d);
        if (truth) truth->push_back(d);
    }
    return c;
}

// Points a side that give the lens below a sample spacing of about `spacing`.
inline std::size_t lensPointsPerSide(float edgeAngleDeg, float radius, float spacing) {
    const double d = radius * std::cos(edgeAngleDeg * std::numbers::pi / 360.0);
    const double capArea = 2.0 * std::numbers::pi * radius * (radius - d);
    return static_cast<std::size_t>(capArea / (spacing * spacing));
}

// A lens: two spherical caps that meet at a sharp rim of the given dihedral angle, like the
// margin of a thin blade (seed paper section IV, Fig. 4). `truth` gets the true outward normal
// of each point; `noise` moves points along it; `sidePhase` turns the bottom cap's lattice
// against the top's.
inline PointCloud lens(float edgeAngleDeg, float radius, std::size_t perSide, std::vector<Eigen::Vector3f>& truth,
                       float noise = 0.f, unsigned seed = 1, double sidePhase = 0.5) {
    const double half = edgeAngleDeg * std::numbers::pi / 360.0;
    const double d = radius * std::cos(half);  // sphere centres at -d (top cap) and +d (bottom)
    PointCloud c;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    std::mt19937 rng(seed);
    std::normal_distribution<float> gauss(0.f, 1.f);
    for (int side = 0; side < 2; ++side)
        for (std::size_t i = 0; i < perSide; ++i) {
            // Uniform in height on a sphere is uniform in area.
            const double t = d / radius + (1.0 - d / radius) * (static_cast<double>(i) + 0.5) / static_cast<double>(perSide);
            const double r = std::sqrt(1.0 - t * t);
            const double phi = golden * static_cast<double>(i) + side * sidePhase;
            const Eigen::Vector3d dir(r * std::cos(phi), r * std::sin(phi), side == 0 ? t : -t);
            const Eigen::Vector3d centre(0, 0, side == 0 ? -d : d);
            const Eigen::Vector3f p = (centre + radius * dir).cast<float>();
            c.addPoint(p + (noise > 0 ? noise * gauss(rng) : 0.f) * dir.cast<float>());
            truth.push_back(dir.cast<float>());
        }
    return c;
}

}  // namespace lithoscan::test
