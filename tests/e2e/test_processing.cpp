// From board to artifacts (issue 6) end to end: lithoscan-gantry-sim scans calibration spheres
// (its deliberate head errors written with --truth), `lithoscan-cli calibrate` must recover the
// true heads to 0.02 mm and 0.01 degrees; then a board scanned with the same heads goes
// through `lithoscan-cli process`: every artifact once, the close pair flagged, meshes on the
// ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include <nlohmann/json.hpp>

#include "acquisition/head_model.h"
#include "e2e/run_command.h"
#include "geometry/knn_index.h"
#include "e2e/sim_process.h"
#include "io/mesh_io.h"
#include "mesh/surface_distance.h"
#include "synthetic/board_scene.h"
#include "synthetic/scene_json.h"
#include "test_support.h"

using namespace lithoscan;
using lithoscan::test::runCommand;
using lithoscan::test::ScratchDir;
using lithoscan::test::SimProcess;
using nlohmann::json;

namespace {

const std::vector<std::string> kSpheres = {"--calibration-sphere", "130,112",    "--calibration-sphere", "200,160,30",
                                           "--calibration-sphere", "270,140",    "--calibration-sphere", "160,205,20",
                                           "--calibration-sphere", "250,200"};

test::CommandResult scan(const SimProcess& sim, const std::filesystem::path& session, const std::string& region, const ScratchDir& dir) {
    return runCommand(LITHOSCAN_CLI, "scan --quiet --motion '" + sim.motion() + "' --sensors '" + sim.sensors() + "' --session '" +
                                         session.string() + "' --region " + region + " --pitch 0.5",
                      dir.path());
}

json readJson(const std::filesystem::path& p) {
    std::ifstream f(p);
    return json::parse(f);
}

Eigen::Vector3d v3(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

double degreesBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

// Scans the spheres and calibrates; returns the session folder.
std::filesystem::path calibrate(const ScratchDir& dir) {
    const auto session = dir / "calibration-session";
    std::vector<std::string> args = {"--artifacts", "0", "--speed", "40", "--truth", (dir / "truth.json").string()};
    args.insert(args.end(), kSpheres.begin(), kSpheres.end());
    {
        SimProcess sim(dir.path(), args);
        EXPECT_TRUE(sim.ready()) << sim.log();
        const auto s = scan(sim, session, "60,80,340,240", dir);
        EXPECT_EQ(s.exitCode, 0) << s.out << s.err;
    }
    const auto r = runCommand(LITHOSCAN_CLI, "calibrate --session '" + session.string() + "' --target '" + (dir / "truth.json").string() + "' --json",
                              dir.path());
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
    return session;
}

}  // namespace

TEST(ProcessingE2E, CalibrationRecoversTheSimulatorsHeadErrors) {
    ScratchDir dir;
    const auto session = calibrate(dir);
    const json truth = readJson(dir / "truth.json");
    const json cal = readJson(session / "calibration.json");
    ASSERT_EQ(cal["heads"].size(), 4u);
    for (int h = 0; h < 4; ++h) {
        const auto& t = truth["heads"][h];
        const auto& c = cal["heads"][h];
        ASSERT_TRUE(c["ok"].get<bool>()) << c["message"];
        acq::HeadCalibration rec = acq::nominalCalibration(headFromIndex(h));
        for (std::size_t i = 0; i < 3; ++i) {
            rec.offset[i] = c["offset"][i].get<float>();
            rec.rotation[i] = c["rotation"][i].get<float>();
        }
        const acq::HeadGeometry got = acq::geometryFromCalibration(rec);
        const Eigen::Vector3d laser = v3(t["true"]["laser"]), lateral = v3(t["true"]["lateral"]);
        const Eigen::Vector3d origin = v3(t["true"]["origin"]) + t["refraction_offset_mm"].get<double>() * laser;
        const double eo = (got.origin - origin).norm(), el = degreesBetween(got.laser, laser), et = degreesBetween(got.lateral, lateral);
        std::printf("head %d: origin %.4f mm, laser %.5f deg, lateral %.5f deg; rms %.4f mm over %d points\n", h, eo, el, et,
                    c["rms_after_mm"].get<double>(), c["points"].get<int>());
        EXPECT_LT(eo, 0.02);
        EXPECT_LT(el, 0.01);
        EXPECT_LT(et, 0.01);
    }
}

TEST(ProcessingE2E, ABoardScannedAndProcessed) {
    ScratchDir dir;
    const auto calSession = calibrate(dir);
    synth::BoardOptions bo;
    bo.artifacts = 4;
    bo.seed = 5;
    bo.maxLength = 55;
    bo.closePairs = 1;
    bo.closeGap = 2.0;
    const synth::BoardScene scene = synth::makeBoardScene(bo);
    synth::writeBoardScene(dir / "scene.json", scene);
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const auto& a : scene.artifacts)
        for (const auto& p : a.footprint) {
            x0 = std::min(x0, p.x()); y0 = std::min(y0, p.y());
            x1 = std::max(x1, p.x()); y1 = std::max(y1, p.y());
        }
    char region[128];
    std::snprintf(region, sizeof region, "%.1f,%.1f,%.1f,%.1f", std::max(0.0, x0 - 5), std::max(0.0, y0 - 5), std::min(1050.0, x1 + 5),
                  std::min(550.0, y1 + 5));
    const auto session = dir / "board-session";
    {
        SimProcess sim(dir.path(), {"--scene", (dir / "scene.json").string(), "--speed", "60"});
        ASSERT_TRUE(sim.ready()) << sim.log();
        const auto s = scan(sim, session, region, dir);
        ASSERT_EQ(s.exitCode, 0) << s.out << s.err;
    }
    std::filesystem::copy_file(calSession / "calibration.json", session / "calibration.json");
    const auto out = dir / "artifacts";
    const auto catalogue = dir / "board.lithocat";
    const auto r = runCommand(LITHOSCAN_CLI, "process --session '" + session.string() + "' --out '" + out.string() +
                                                 "' --threads 2 --json --catalogue '" + catalogue.string() + "' --inventory-pattern 'E2E-{n:02}'",
                              dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["calibration"], "calibration.json");
    ASSERT_EQ(j["artifacts"].get<int>(), 4);
    EXPECT_EQ(j["failed"].get<int>(), 0);
    int closeFlagged = 0;
    for (const auto& g : j["grouping"]["groups"]) closeFlagged += g["close"].empty() ? 0 : 1;
    EXPECT_EQ(closeFlagged, 2);
    // Each artifact's mesh, back on the board, against the scene artifact nearest its centre.
    for (const auto& a : j["artifact_records"]) {
        const int g = a["group"].get<int>();
        char stem[32];
        std::snprintf(stem, sizeof stem, "artifact-%03d", g);
        ASSERT_TRUE(std::filesystem::exists(out / (std::string(stem) + ".ply")));
        ASSERT_TRUE(std::filesystem::exists(out / (std::string(stem) + ".json")));
        IndexedMesh mesh = readMesh(out / (std::string(stem) + "-mesh.ply"));
        Eigen::Matrix4d T;
        for (int i = 0; i < 4; ++i)
            for (int k = 0; k < 4; ++k) T(i, k) = a["board_from_artifact"][i][k].get<double>();
        for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
            mesh.vertices.setPosition(i, (T.topLeftCorner<3, 3>() * mesh.vertices.position(i).cast<double>() + T.topRightCorner<3, 1>()).cast<float>());
        const Eigen::Vector3d c = v3(a["board_position_mm"]);
        std::size_t best = 0;
        double bestD = 1e9;
        for (std::size_t k = 0; k < scene.artifacts.size(); ++k) {
            const Eigen::Vector3d t = scene.artifacts[k].pose.translation;
            const double d = std::hypot(t.x() - c.x(), t.y() - c.y());
            if (d < bestD) { bestD = d; best = k; }
        }
        const synth::StoneTool truth = synth::posedArtifact(scene, best);
        const SurfaceComparison cmp = compareWithReference(mesh, SurfaceDistance(truth.mesh), 0.1);
        const double before = a["points"]["before_merging"].get<double>(), after = a["points"]["after_merging"].get<double>();
        std::printf("artifact %d: %.0f -> %.0f points, %zu triangles, p95 %.3f mm, max %.3f mm\n", g, before, after, mesh.triangles.size(),
                    cmp.p95Distance, cmp.maxDistance);
        EXPECT_LT(after, before);
        EXPECT_LE(cmp.p95Distance, 0.5);  // one spacing (the scan's 0.5 mm pitch)

        // No double layers: the merged cloud's spacing is a single head's (within 10 %), and
        // hardly any point has a twin closer than a quarter of it (the strips that two scan
        // lines share, or two heads' views of one place, would).
        const PointCloud merged = readPointCloud(out / (std::string(stem) + ".ply"));
        std::vector<Eigen::Vector3f> keyHead, all;
        for (std::size_t i = 0; i < merged.size(); ++i) {
            all.push_back(merged.position(i));
            if (merged.head(i) == Head::A) keyHead.push_back(merged.position(i));
        }
        const NeighborTable nAll = KnnIndex(std::span<const Eigen::Vector3f>(all)).allNeighbors(1);
        const double spacingAll = meanSpacing(nAll);
        const double spacingKey = meanSpacing(KnnIndex(std::span<const Eigen::Vector3f>(keyHead)).allNeighbors(1));
        std::size_t twins = 0;
        for (std::size_t i = 0; i < all.size(); ++i)
            twins += std::sqrt(nAll.squaredDistances(i)[0]) < 0.25 * spacingKey ? 1 : 0;
        std::printf("  spacing merged %.3f mm, head A %.3f mm; %zu of %zu points with a twin\n", spacingAll, spacingKey, twins, all.size());
        EXPECT_NEAR(spacingAll / spacingKey, 1.0, 0.1);
        EXPECT_LT(twins, all.size() / 100);

        // The same artifact in the catalogue (issue 14): its mesh, cloud and provenance.
        char inventory[16];
        std::snprintf(inventory, sizeof inventory, "E2E-%02d", g);
        const auto shown = runCommand(LITHOSCAN_CLI, "catalogue show '" + catalogue.string() + "' " + inventory + " --json", dir.path());
        ASSERT_EQ(shown.exitCode, 0) << shown.out << shown.err;
        const json rec = json::parse(shown.out);
        EXPECT_EQ(rec["mesh"]["faces"].get<std::size_t>(), mesh.triangles.size());
        EXPECT_EQ(rec["cloud"]["points"].get<std::size_t>(), merged.size());
        EXPECT_EQ(rec["provenance"]["device"], "LSHUB-SIM-0001");
        EXPECT_EQ(rec["provenance"]["placement"]["group"].get<int>(), g);
        EXPECT_EQ(rec["provenance"]["stages"].size(), 6u);
    }
    const auto listed = runCommand(LITHOSCAN_CLI, "catalogue list '" + catalogue.string() + "' --json", dir.path());
    ASSERT_EQ(listed.exitCode, 0) << listed.err;
    EXPECT_EQ(json::parse(listed.out).size(), 4u);
    const auto checked = runCommand(LITHOSCAN_CLI, "catalogue check '" + catalogue.string() + "'", dir.path());
    EXPECT_EQ(checked.exitCode, 0) << checked.out << checked.err;
}
