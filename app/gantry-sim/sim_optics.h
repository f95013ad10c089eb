// The simulator's laser heads: each head's profiles are measured by casting its laser rays at
// the board scene and keeping a hit only where the head's camera also sees it (occlusion on
// both paths, DESIGN.md section 5), with gaussian range noise, dropouts, a refraction offset for
// the heads under the glass, and the hub's quantisation (0.01 mm, 0 = no return).
//
// Method: the rays of one scan line (fixed carriage y, every trigger position x = k * pitch,
// every lateral sample i) are parallel, so a point p maps affinely to (k, i, range); every
// triangle is rasterised exactly onto that integer grid, keeping the nearest range (a z-buffer
// along the laser). The camera is a shadow map: the scene rasterised along the camera direction,
// keeping the depth nearest the camera; a laser hit is seen when it is no farther than that
// depth plus a bias. One line costs two rasterisations per head of the triangles within the
// line's band, computed once per line and shared by every profile of it.
//
// Noise and dropouts are a hash of (seed, head, x, y, native sample), so a profile measured
// again at the same place gives the same ranges: a rescan returns the same points.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "acquisition/head_model.h"
#include "mesh/indexed_mesh.h"

namespace lithoscan::sim {

struct OpticsOptions {
    double noiseSigma = 0.02;         // mm, gaussian range noise
    double dropout = 0.002;           // probability that a sample gives no return
    double glassThickness = 8.0;      // mm, the board's glass below z = 0
    double refractiveIndex = 1.52;
    double cameraCell = 0.125;        // mm, shadow-map resolution
    double cameraBias = 0.3;          // mm
    std::uint64_t seed = 1;
};

// The apparent range shortening of a slab (Snell): t * (1 - cos(theta) / sqrt(n^2 - sin^2 theta)).
double refractionOffset(const OpticsOptions& o, double incidenceRad);

struct LineRaster {
    std::int32_t yUm = 0;
    std::uint32_t pitchUm = 0;
    std::uint16_t step = 1;
    int points = 0;          // per profile
    std::int64_t kMin = 0;   // trigger index of row 0 (x = kMin * pitch)
    std::int64_t rows = 0;
    std::array<std::vector<std::uint16_t>, 4> ranges;  // [head][(k - kMin) * points + i]

    bool covers(std::int64_t k) const noexcept { return k >= kMin && k < kMin + rows; }
    const std::uint16_t* profile(int head, std::int64_t k) const noexcept {
        return ranges[static_cast<std::size_t>(head)].data() + (k - kMin) * points;
    }
};

class ProfileCaster {
public:
    // `truth`: the heads' real poses (the factory calibration differs slightly on purpose).
    ProfileCaster(const IndexedMesh& scene, std::array<acq::HeadGeometry, 4> truth, OpticsOptions options,
                  double xMin, double xMax);

    // The raster of the line at carriage y (micrometres) for the given pitch and lateral step;
    // cached, so the profiles of one line share it. Thread-safe.
    std::shared_ptr<const LineRaster> line(std::int32_t yUm, std::uint32_t pitchUm, std::uint16_t step);

    const OpticsOptions& options() const noexcept { return opt_; }
    std::size_t triangleCount() const noexcept { return tris_.size(); }

private:
    struct Tri {
        Eigen::Vector3d a, b, c;
        float yMin, yMax;
    };
    void castHead(int head, LineRaster& line, const std::vector<const Tri*>& band) const;

    std::vector<Tri> tris_;
    std::array<acq::HeadGeometry, 4> truth_;
    OpticsOptions opt_;
    double xMin_, xMax_;
    std::mutex mutex_;
    std::vector<std::shared_ptr<const LineRaster>> cache_;  // most recent last
};

}  // namespace lithoscan::sim
