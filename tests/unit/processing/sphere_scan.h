// Heads scanning calibration spheres, computed exactly: every laser ray of every profile is
// intersected with the spheres (the nearest hit counts when the head's camera faces it), with
// the true head poses, the glass's range offset for heads C and D, gaussian noise and the hub's
// 0.01 mm quantisation, as lithoscan-gantry-sim measures (app/gantry-sim/sim_optics.h), but
// without meshes, so calibration tests run in a fraction of a second.
#pragma once

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "acquisition/head_model.h"
#include "processing/board_points.h"
#include "processing/sphere_fit.h"

namespace lithoscan::test {

struct SimulatedHeads {
    proc::HeadCalibrations reported;
    std::array<acq::HeadGeometry, 4> truth;
    std::array<double, 4> refraction{};  // mm: ranges of C and D come out this much short
    // What a perfect calibration gives: the true axes, the origin with the range offset folded in.
    Eigen::Vector3d effectiveOrigin(int h) const { return truth[h].origin + refraction[h] * truth[h].laser; }
};

// As the simulator's makeSimHeads: factory = nominal + up to 1 mm, 5 mrad; truth = factory +
// up to 0.3 mm, 2 mrad per axis.
inline SimulatedHeads simulatedHeads(std::uint64_t seed) {
    SimulatedHeads s;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int h = 0; h < 4; ++h) {
        auto c = acq::nominalCalibration(headFromIndex(h));
        for (int i = 0; i < 3; ++i) {
            c.offset[i] += static_cast<float>(1.0 * u(rng));
            c.rotation[i] = static_cast<float>(0.005 * u(rng));
        }
        s.reported[h] = c;
        auto t = c;
        for (int i = 0; i < 3; ++i) {
            t.offset[i] += static_cast<float>(0.3 * u(rng));
            t.rotation[i] += static_cast<float>(0.002 * u(rng));
        }
        s.truth[h] = acq::geometryFromCalibration(t);
        if (h >= 2) {
            const double th = std::acos(std::min(1.0, std::abs(s.truth[h].laser.z()))), n = 1.52;
            s.refraction[h] = 8.0 * (1.0 - std::cos(th) / std::sqrt(n * n - std::sin(th) * std::sin(th)));
        }
    }
    return s;
}

struct SphereScan {
    std::vector<double> lineY;     // carriage y of each line
    double x0 = 0, x1 = 0;         // triggers from x0 to x1
    double pitch = 0.5;
    int step = 5;                  // native samples per sample
    double noise = 0.02;
    std::uint64_t seed = 1;
};

inline proc::BoardSamples scanSpheres(const SimulatedHeads& heads, const std::vector<proc::Sphere>& spheres, const SphereScan& o) {
    proc::BoardSamples out;
    std::mt19937_64 rng(o.seed);
    std::normal_distribution<double> noise(0, o.noise);
    const int n = acq::kNativePoints / o.step;
    const double spacing = acq::kNativeSpacingUm * 1e-3 * o.step;
    for (double Y : o.lineY)
        for (long k = std::lround(o.x0 / o.pitch); k <= std::lround(o.x1 / o.pitch); ++k) {
            const double X = k * o.pitch;
            for (int h = 0; h < 4; ++h) {
                const auto& g = heads.truth[h];
                for (int i = 0; i < n; ++i) {
                    const double u = acq::lateralOf(i, n, spacing);
                    const Eigen::Vector3d q = Eigen::Vector3d(X, Y, 0) + g.origin + u * g.lateral;
                    double best = 1e30;
                    Eigen::Vector3d normal;
                    for (const auto& s : spheres) {
                        const Eigen::Vector3d d = q - s.centre;
                        const double b = g.laser.dot(d), c = d.squaredNorm() - s.radius * s.radius, disc = b * b - c;
                        if (disc <= 0) continue;
                        const double t = -b - std::sqrt(disc);
                        if (t > 0 && t < best) {
                            best = t;
                            normal = (q + t * g.laser - s.centre) / s.radius;
                        }
                    }
                    if (best > 1e29 || normal.dot(g.camera) <= 0) continue;
                    const double r = std::round((best - heads.refraction[h] + noise(rng)) / acq::kRangeUnit) * acq::kRangeUnit;
                    if (r < acq::kRangeMin || r > acq::kRangeMax) continue;
                    out[h].s.emplace_back(X, Y, u, r);
                }
            }
        }
    return out;
}

}  // namespace lithoscan::test
