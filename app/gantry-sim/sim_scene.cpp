#include "gantry-sim/sim_scene.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lithoscan::sim {

SimHeads makeSimHeads(std::uint64_t seed) {
    SimHeads s;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int h = 0; h < 4; ++h) {
        auto c = acq::nominalCalibration(headFromIndex(h));
        if (seed != 0)
            for (int i = 0; i < 3; ++i) {
                c.offset[i] += static_cast<float>(1.0 * u(rng));
                c.rotation[i] = static_cast<float>(0.005 * u(rng));
            }
        s.reported[h] = c;
        auto t = c;
        if (seed != 0)
            for (int i = 0; i < 3; ++i) {
                t.offset[i] += static_cast<float>(0.3 * u(rng));
                t.rotation[i] += static_cast<float>(0.002 * u(rng));
            }
        s.truth[h] = acq::geometryFromCalibration(t);
    }
    return s;
}

IndexedMesh sphereMesh(const CalibrationSphere& s, int rings) {
    IndexedMesh m;
    const int segs = 2 * rings;
    const Eigen::Vector3f c(static_cast<float>(s.x), static_cast<float>(s.y), static_cast<float>(s.centreZ()));
    m.vertices.addPoint(c + Eigen::Vector3f(0, 0, static_cast<float>(s.radius)));
    for (int r = 1; r < rings; ++r) {
        const double th = std::numbers::pi * r / rings;
        for (int k = 0; k < segs; ++k) {
            const double ph = 2 * std::numbers::pi * k / segs;
            m.vertices.addPoint(c + static_cast<float>(s.radius) *
                                        Eigen::Vector3f(static_cast<float>(std::sin(th) * std::cos(ph)),
                                                        static_cast<float>(std::sin(th) * std::sin(ph)),
                                                        static_cast<float>(std::cos(th))));
        }
    }
    m.vertices.addPoint(c - Eigen::Vector3f(0, 0, static_cast<float>(s.radius)));
    const auto ring = [&](int r, int k) { return static_cast<std::uint32_t>(1 + (r - 1) * segs + (k % segs)); };
    const auto south = static_cast<std::uint32_t>(m.vertices.size() - 1);
    for (int k = 0; k < segs; ++k) m.triangles.push_back({0, ring(1, k), ring(1, k + 1)});
    for (int r = 1; r + 1 < rings; ++r)
        for (int k = 0; k < segs; ++k) {
            m.triangles.push_back({ring(r, k), ring(r + 1, k), ring(r + 1, k + 1)});
            m.triangles.push_back({ring(r, k), ring(r + 1, k + 1), ring(r, k + 1)});
        }
    for (int k = 0; k < segs; ++k) m.triangles.push_back({ring(rings - 1, k), south, ring(rings - 1, k + 1)});
    return m;
}

void appendMesh(IndexedMesh& a, const IndexedMesh& b) {
    const auto base = static_cast<std::uint32_t>(a.vertices.size());
    for (std::size_t i = 0; i < b.vertices.size(); ++i) a.vertices.addPoint(b.vertices.position(i));
    for (const auto& t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    if (a.hasFaceLabels() || b.hasFaceLabels()) {
        a.faceLabels.resize(a.triangles.size() - b.triangles.size(), 0);
        for (std::size_t i = 0; i < b.triangles.size(); ++i) a.faceLabels.push_back(b.hasFaceLabels() ? b.faceLabels[i] : 0);
    }
}

void writeTruth(const std::filesystem::path& path, const TruthInfo& t) {
    using nlohmann::json;
    json heads = json::array();
    for (int h = 0; h < 4; ++h) {
        const auto& r = t.heads->reported[h];
        const auto& g = t.heads->truth[h];
        auto v3 = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
        heads.push_back({{"head", std::string(1, headLetter(headFromIndex(h)))},
                         {"reported", {{"offset", {r.offset[0], r.offset[1], r.offset[2]}},
                                       {"rotation", {r.rotation[0], r.rotation[1], r.rotation[2]}}}},
                         {"true", {{"origin", v3(g.origin)}, {"laser", v3(g.laser)}, {"lateral", v3(g.lateral)},
                                   {"camera", v3(g.camera)}}},
                         {"refraction_offset_mm", t.refraction[h]}});
    }
    json j = {{"format", "lithoscan-gantry-truth"}, {"version", 1}, {"heads", heads},
              {"glass", {{"thickness_mm", t.glassThickness}, {"refractive_index", t.refractiveIndex}}},
              {"noise_sigma_mm", t.noiseSigma}, {"dropout", t.dropout},
              {"note", "ranges of heads under the glass are shortened by refraction_offset_mm; "
                       "true axes = R(reported rotation + error) * nominal, see docs/acquisition.md"}};
    if (t.sphere) j["calibration_sphere"] = {{"centre", {t.sphere->x, t.sphere->y, t.sphere->centreZ()}}, {"radius", t.sphere->radius}};
    json spheres = json::array();
    for (const auto& s : t.spheres) spheres.push_back({{"centre", {s.x, s.y, s.centreZ()}}, {"radius", s.radius}});
    if (!t.spheres.empty()) j["calibration_spheres"] = spheres;
    std::ofstream f(path);
    f << j.dump(2) << "\n";
    if (!f) throw IoError(path, "cannot write the simulator's truth file");
}

}  // namespace lithoscan::sim
