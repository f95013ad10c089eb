// lithoscan-cli demo: the headless main job. It lays synthetic tools on the board, scans the
// board on the simulated gantry (lithoscan-gantry-sim, issue 5; board-scan.ply), and, until the
// whole-board pipeline exists (issue 6: grouping, registration, merging), "scans" each tool with
// the scan sampler, reconstructs it, and writes clouds, meshes and the scene into a folder.
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "base/error.h"
#include "cli/command.h"
#include "cli/demo_gantry.h"
#include "io/mesh_io.h"
#include "mesh/mesh_stats.h"
#include "mesh/surface_distance.h"
#include "reconstruction/reconstruction.h"
#include "synthetic/board_scene.h"
#include "synthetic/scan_sampler.h"
#include "synthetic/scene_json.h"
#include "synthetic/tool_types.h"

namespace lithoscan::cli {
namespace {

struct DemoArgs {
    std::string out = "lithoscan-demo";
    int artifacts = 6;
    std::uint64_t seed = 1;
    double spacing = 0.3;
    double noise = 0.02;
    bool gantry = true;
    double gantryPitch = 1.0;
};

void runDemo(const DemoArgs& a) {
    namespace fs = std::filesystem;
    const auto t0 = std::chrono::steady_clock::now();
    std::error_code ec;
    fs::create_directories(a.out, ec);
    if (ec) throw IoError(a.out, "cannot create the demo folder: " + ec.message());

    synth::BoardOptions options;
    options.artifacts = a.artifacts;
    options.seed = a.seed;
    options.closePairs = a.artifacts >= 4 ? 1 : 0;
    const synth::BoardScene scene = synth::makeBoardScene(options);
    const fs::path scenePath = fs::path(a.out) / "scene.json";
    synth::writeBoardScene(scenePath, scene);
    std::cout << "demo: " << scene.artifacts.size() << " synthetic stone tools on the " << scene.boardWidth << " x "
              << scene.boardDepth << " mm board (seed " << a.seed << ") -> " << scenePath.string() << "\n";
    if (a.gantry) scanOnSimulatedGantry(scene, scenePath, a.out, a.gantryPitch);
    std::cout << "  scanning at " << a.spacing << " mm with " << a.noise << " mm noise, then reconstructing\n\n";
    std::cout << std::left << std::setw(4) << "id" << std::setw(14) << "type" << std::right << std::setw(9) << "length"
              << std::setw(9) << "points" << std::setw(10) << "triangles" << std::setw(8) << "layers" << std::setw(7)
              << "holes" << std::setw(11) << "p95 err" << std::setw(8) << "sec" << "\n";
    for (std::size_t i = 0; i < scene.artifacts.size(); ++i) {
        const synth::StoneTool tool = synth::posedArtifact(scene, i);
        synth::SampleOptions sample;
        sample.spacing = a.spacing;
        sample.noise = a.noise;
        sample.seed = a.seed * 1000 + i;
        const synth::SampledCloud scan = synth::sampleScan(tool.mesh, sample);
        const std::string stem = "artifact-" + std::to_string(scene.artifacts[i].id);
        writeMesh(fs::path(a.out) / (stem + "-truth.ply"), tool.mesh);
        writePointCloud(fs::path(a.out) / (stem + "-scan.ply"), scan.cloud);

        ReconstructionReport report;
        const IndexedMesh mesh = reconstruct(scan.cloud, {}, {}, &report);
        writeMesh(fs::path(a.out) / (stem + "-mesh.ply"), mesh);
        const MeshStats stats = computeMeshStats(mesh);
        const SurfaceComparison cmp = compareWithReference(mesh, SurfaceDistance(tool.mesh));
        std::cout << std::left << std::setw(4) << scene.artifacts[i].id << std::setw(14) << synth::toolTypeName(tool.type)
                  << std::right << std::fixed << std::setprecision(1) << std::setw(7) << tool.length << "mm"
                  << std::setw(9) << scan.cloud.size() << std::setw(10) << mesh.triangles.size() << std::setw(8)
                  << (report.layersUsed ? "2" : "1") << std::setw(7) << stats.boundaryLoops << std::setprecision(3)
                  << std::setw(9) << cmp.p95Distance << "mm" << std::setprecision(2) << std::setw(8)
                  << report.secondsTotal << "\n";
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "\nwrote scene.json and, per artifact, -truth.ply (ground truth), -scan.ply (points) and -mesh.ply"
              << " (reconstruction) into " << a.out << " in " << std::setprecision(1) << seconds << " s\n";
}

}  // namespace

void addDemoCommand(CLI::App& root) {
    auto args = std::make_shared<DemoArgs>();
    CLI::App* cmd = root.add_subcommand("demo", "Lay synthetic stone tools on the board, scan and reconstruct them");
    cmd->add_option("--out", args->out, "Folder for the scene, clouds and meshes")->capture_default_str();
    cmd->add_option("--artifacts", args->artifacts, "How many tools")->check(CLI::Range(1, 300))->capture_default_str();
    cmd->add_option("--seed", args->seed, "Seed of the board")->capture_default_str();
    cmd->add_option("--spacing", args->spacing, "Scan spacing in mm")->check(CLI::Range(0.05, 5.0))->capture_default_str();
    cmd->add_option("--noise", args->noise, "Scan noise in mm")->check(CLI::Range(0.0, 1.0))->capture_default_str();
    cmd->add_flag("--gantry,!--no-gantry", args->gantry, "Also scan the board on lithoscan-gantry-sim (default on)");
    cmd->add_option("--gantry-pitch", args->gantryPitch, "Pitch of the gantry scan in mm")->capture_default_str();
    cmd->callback([args] { runDemo(*args); });
}

}  // namespace lithoscan::cli
