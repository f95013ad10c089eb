// lithoscan-cli demo: the headless main job, the whole procedure of the seed paper on the
// simulated gantry (issues 5 and 6):
//   1. the calibration artifact (five spheres on stand-offs) is scanned and the four heads are
//      calibrated from it (the simulator's heads carry deliberate errors; its truth file tells
//      how close the calibration came);
//   2. synthetic stone tools are laid on the board (scene.json) and the board is scanned;
//   3. the board's points are grouped into artifacts, and each artifact is merged, registered,
//      reconstructed and its holes filled in worker threads (process_session.h);
//   4. each mesh is compared with the ground truth of the tool it was found to be.
// Everything is left in the output folder: both sessions, calibration.json, scene.json and,
// per artifact, its merged cloud, mesh and record (artifacts/).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "cli/command.h"
#include "mesh/surface_distance.h"
#include "pipeline/calibration_job.h"
#include "pipeline/session_job.h"
#include "pipeline/simulated_gantry.h"
#include "processing/head_calibration.h"
#include "synthetic/board_scene.h"
#include "synthetic/scene_json.h"
#include "synthetic/tool_types.h"

namespace lithoscan::cli {
namespace {

namespace fs = std::filesystem;

struct DemoArgs {
    std::string out = "lithoscan-demo";
    int artifacts = 6;
    std::uint64_t seed = 1;
    double pitch = 0.5;
    double noise = 0.02;
    double speed = 100;
};

std::string fixed(double v, int digits) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}

std::vector<std::string> simArgs(const DemoArgs& a, std::vector<std::string> args) {
    args.insert(args.end(), {"--speed", fixed(a.speed, 1), "--noise", fixed(a.noise, 4)});
    return args;
}

using pipeline::SimulatedGantry;

// Prints a line per scanned line under `what`, and the total at the end.
void scanWithLog(const SimulatedGantry& gantry, const acq::ScanRegion& region, double pitch, const fs::path& session,
                 const std::string& what) {
    const auto t0 = std::chrono::steady_clock::now();
    std::cout << what << ": " << acq::planRaster(region, {.pitch = pitch}).describe() << "\n" << std::flush;
    const PointCloud points = pipeline::scanOnGantry(gantry, region, pitch, session, [&](int done, int total) {
        std::cout << "  line " << done << "/" << total << "\n" << std::flush;
    });
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << what << ": " << points.size() << " points in " << fixed(s, 1) << " s -> " << session.string() << "\n";
}

// Step 1: scans the spheres, calibrates the heads and stores calibration.json in the session.
fs::path calibrate(const DemoArgs& a) {
    const fs::path truthFile = fs::path(a.out) / "calibration-truth.json", session = fs::path(a.out) / "calibration-session";
    {
        SimulatedGantry gantry(a.out, "calibration", simArgs(a, pipeline::demoSphereArgs(truthFile)));
        scanWithLog(gantry, pipeline::kDemoSphereRegion, a.pitch, session,
                    "calibration scan (" + std::to_string(pipeline::kDemoSpheres.size()) + " spheres)");
    }
    const proc::CalibrationResult r = pipeline::calibrateSession(session, truthFile);
    for (const auto& h : r.heads) std::cout << "  " << pipeline::describeHead(h) << "\n";
    if (!r.ok()) throw Error("the demo's head calibration failed (see above); nothing was processed");
    std::cout << "calibration: " << fixed(r.seconds, 1) << " s -> " << (session / proc::kCalibrationFile).string() << "\n\n";
    return session / proc::kCalibrationFile;
}

// The scene's tool whose centre on the board is nearest to a group's centroid.
std::size_t nearestTool(const synth::BoardScene& scene, const Eigen::Vector3d& c) {
    std::size_t best = 0;
    double bestD = 1e300;
    for (std::size_t k = 0; k < scene.artifacts.size(); ++k) {
        const Eigen::Vector3d t = scene.artifacts[k].pose.translation;
        const double d = std::hypot(t.x() - c.x(), t.y() - c.y());
        if (d < bestD) bestD = d, best = k;
    }
    return best;
}

void runDemo(const DemoArgs& a) {
    const auto t0 = std::chrono::steady_clock::now();
    std::error_code ec;
    fs::create_directories(a.out, ec);
    if (ec) throw IoError(a.out, "cannot create the demo folder: " + ec.message());

    const fs::path calibration = calibrate(a);

    synth::BoardOptions options;
    options.artifacts = a.artifacts;
    options.seed = a.seed;
    options.closePairs = a.artifacts >= 4 ? 1 : 0;
    const synth::BoardScene scene = synth::makeBoardScene(options);
    const fs::path scenePath = fs::path(a.out) / "scene.json";
    synth::writeBoardScene(scenePath, scene);
    std::cout << scene.artifacts.size() << " synthetic stone tools on the " << scene.boardWidth << " x " << scene.boardDepth
              << " mm board (seed " << a.seed << ") -> " << scenePath.string() << "\n";
    const fs::path session = fs::path(a.out) / "board-session";
    {
        SimulatedGantry gantry(a.out, "board", simArgs(a, {"--scene", fs::absolute(scenePath).string()}));
        scanWithLog(gantry, pipeline::regionAround(scene, 5), a.pitch, session, "board scan");
    }
    fs::copy_file(calibration, session / proc::kCalibrationFile, fs::copy_options::overwrite_existing);

    pipeline::SessionProcessing job;
    job.session = session;
    job.out = fs::path(a.out) / "artifacts";
    // A fresh catalogue for each run, so that its rows are this board's.
    const fs::path catalogue = fs::path(a.out) / "demo.lithocat";
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(catalogue.string() + suffix, ec);
    job.catalogue = catalogue.string();
    job.inventoryPattern = "DEMO-{n:03}";
    job.collection = "demo";
    std::size_t flagged = 0;
    job.onGroups = [&](const proc::GroupingResult& g) {
        std::cout << "grouping: " << g.groups.size() << " artifacts found (" << scene.artifacts.size() << " laid on the board), "
                  << g.glassPoints << " glass and " << g.strayPoints << " stray points rejected\n";
        for (const auto& gr : g.groups)
            if (gr.flagged()) ++flagged, std::cout << "  group " << gr.id << ": " << gr.describeFlags() << "  (a curator confirms)\n";
        std::cout << "\n" << std::left << std::setw(4) << "id" << std::setw(14) << "tool" << std::right << std::setw(9) << "length"
                  << std::setw(18) << "points (merged)" << std::setw(10) << "triangles" << std::setw(8) << "layers" << std::setw(8)
                  << "holes" << std::setw(10) << "p95 err" << std::setw(7) << "sec" << "\n";
    };
    job.onArtifact = [&](const proc::ArtifactOutput& out) {
        const auto& r = out.record;
        const std::size_t k = nearestTool(scene, r.boardCentroid);
        const synth::StoneTool truth = synth::posedArtifact(scene, k);
        std::cout << std::left << std::setw(4) << r.group << std::setw(14) << synth::toolTypeName(truth.type) << std::right
                  << std::setw(7) << fixed(truth.length, 1) << "mm";
        if (!r.ok) {
            std::cout << "  FAILED: " << r.error << "\n";
            return;
        }
        IndexedMesh board = out.mesh.clone();  // back on the board, where the ground truth is
        for (std::size_t i = 0; i < board.vertices.size(); ++i)
            board.vertices.setPosition(i, r.frame.toBoard(board.vertices.position(i).cast<double>()).cast<float>());
        const SurfaceComparison cmp = compareWithReference(board, SurfaceDistance(truth.mesh), static_cast<float>(a.noise));
        std::cout << std::setw(18) << (std::to_string(r.merge.pointsBefore) + " -> " + std::to_string(r.merge.pointsAfter))
                  << std::setw(10) << r.triangles << std::setw(8) << (r.layersUsed ? "2" : "1") << std::setw(8)
                  << (std::to_string(r.holesFilled) + "/" + std::to_string(r.holesFound)) << std::setw(8)
                  << fixed(cmp.p95Distance, 3) << "mm" << std::setw(7) << fixed(r.seconds.total(), 2) << "\n";
    };
    const pipeline::SessionProcessingResult result = pipeline::processSession(job);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "\n" << result.report.artifacts.size() - result.report.failed << " of " << scene.artifacts.size()
              << " tools scanned, grouped, merged, reconstructed and filled in " << fixed(seconds, 1) << " s"
              << (flagged ? " (" + std::to_string(flagged) + " groups flagged for the curator)" : "") << ".\n"
              << "Per artifact: cloud, mesh and record in " << job.out.string() << "; the sessions, calibration.json and"
              << " scene.json (the ground truth) in " << a.out << "\n"
              << "The catalogue: " << catalogue.string() << " (lithoscan-cli catalogue list " << catalogue.string() << ")\n";
    if (result.report.failed) throw ExitCode{3};
}

}  // namespace

void addDemoCommand(CLI::App& root) {
    auto args = std::make_shared<DemoArgs>();
    CLI::App* cmd = root.add_subcommand("demo", "Calibrate the simulated gantry, scan a board of synthetic tools and process it");
    cmd->add_option("--out", args->out, "Folder for the sessions, the scene and the artifacts")->capture_default_str();
    cmd->add_option("--artifacts", args->artifacts, "How many tools")->check(CLI::Range(1, 300))->capture_default_str();
    cmd->add_option("--seed", args->seed, "Seed of the board")->capture_default_str();
    cmd->add_option("--pitch", args->pitch, "Scan pitch in mm (between profiles and between their samples)")
        ->check(CLI::Range(0.1, 6.4))->capture_default_str();
    cmd->add_option("--noise", args->noise, "The heads' range noise in mm")->check(CLI::Range(0.0, 1.0))->capture_default_str();
    cmd->add_option("--speed", args->speed, "The simulated gantry runs this many times faster than a real one")
        ->check(CLI::PositiveNumber)->capture_default_str();
    cmd->callback([args] { runDemo(*args); });
}

}  // namespace lithoscan::cli
