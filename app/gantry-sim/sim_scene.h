// What the simulator scans: a board scene from core/synthetic (or a scene file), optionally
// with a calibration sphere on the glass, and the heads' true and reported poses: the factory
// calibration the hub reports differs from the truth by small deliberate errors, which a
// calibration stage must find. The truth can be written as JSON for the tests of that stage.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "acquisition/head_model.h"
#include "mesh/indexed_mesh.h"
#include "synthetic/board_scene.h"

namespace lithoscan::sim {

struct CalibrationSphere {
    double x = 0, y = 0, radius = 12.5;
    double z = -1;  // centre height; negative: resting on the glass (z = radius)
    double centreZ() const { return z < 0 ? radius : z; }
};

struct SimHeads {
    std::array<acq::HeadCalibration, 4> reported;  // what HELLO says
    std::array<acq::HeadGeometry, 4> truth;        // what the optics use
};

// Reported = nominal + a factory offset (up to 1 mm, 5 mrad); truth = reported + an error of up
// to 0.3 mm and 2 mrad per axis. Deterministic in `seed`; seed 0 gives truth = reported = nominal.
SimHeads makeSimHeads(std::uint64_t seed);

IndexedMesh sphereMesh(const CalibrationSphere& s, int rings = 48);

// Appends `b` to `a`.
void appendMesh(IndexedMesh& a, const IndexedMesh& b);

struct TruthInfo {
    const SimHeads* heads = nullptr;
    double glassThickness = 0, refractiveIndex = 0, noiseSigma = 0, dropout = 0;
    std::array<double, 4> refraction{};
    std::optional<CalibrationSphere> sphere;
    std::vector<CalibrationSphere> spheres;  // every sphere (sphere is the first)
};
void writeTruth(const std::filesystem::path& path, const TruthInfo& t);

}  // namespace lithoscan::sim
