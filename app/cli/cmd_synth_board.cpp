// lithoscan-cli synth-board: a board scene of synthetic tools (core/synthetic/board_scene.h)
// written as JSON, optionally with every posed artifact as a mesh and the whole board as one.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "base/error.h"
#include "cli/command.h"
#include "io/mesh_io.h"
#include "synthetic/board_scene.h"
#include "synthetic/scene_json.h"

namespace lithoscan::cli {
namespace {

struct BoardArgs {
    int artifacts = 0;
    std::uint64_t seed = 1;
    std::string scene;
    std::string meshes;
    std::string boardMesh;
    double minGap = 10.0;
    double border = 10.0;
    int closePairs = 0;
    double closeGap = 2.0;
    std::string types;
    double minLength = 0.0;
    double maxLength = 0.0;
    double edge = 0.0;
    std::size_t maxFaces = 200000;
};

std::vector<synth::ToolType> parseTypes(const std::string& list) {
    std::vector<synth::ToolType> types;
    std::stringstream in(list);
    std::string name;
    while (std::getline(in, name, ',')) {
        if (name.empty()) continue;
        const auto t = synth::parseToolType(name);
        if (!t) throw InvalidArgument("unknown tool type '" + name + "' (known: " + synth::toolTypeList() + ")");
        types.push_back(*t);
    }
    return types;
}

void run(const BoardArgs& a) {
    synth::BoardOptions options;
    options.artifacts = a.artifacts;
    options.seed = a.seed;
    options.minGap = a.minGap;
    options.border = a.border;
    options.closePairs = a.closePairs;
    options.closeGap = a.closeGap;
    options.types = parseTypes(a.types);
    options.minLength = a.minLength;
    options.maxLength = a.maxLength;
    options.targetEdge = a.edge;
    options.maxFaces = a.maxFaces;
    const synth::BoardScene scene = synth::makeBoardScene(options);
    synth::writeBoardScene(a.scene, scene);

    double lo = 1e300, hi = 0.0;
    for (const auto& art : scene.artifacts) {
        lo = std::min(lo, art.tool.length);
        hi = std::max(hi, art.tool.length);
    }
    std::cout << std::fixed << std::setprecision(1);
    std::cout << "synth-board: " << scene.artifacts.size() << " artifacts on the " << scene.boardWidth << " x "
              << scene.boardDepth << " mm board, seed " << scene.seed << " -> " << a.scene << "\n";
    std::cout << "  lengths " << lo << " - " << hi << " mm, min gap " << scene.minGap << " mm, border "
              << scene.border << " mm\n";
    std::cout << "  close pairs: " << scene.closePairs.size();
    for (const auto& p : scene.closePairs) {
        std::cout << (&p == &scene.closePairs.front() ? " (" : ", ") << p.a << "-" << p.b << " " << std::setprecision(2)
                  << p.gap << " mm" << std::setprecision(1);
    }
    std::cout << (scene.closePairs.empty() ? "\n" : ")\n");

    if (!a.meshes.empty()) {
        std::filesystem::create_directories(a.meshes);
        for (std::size_t i = 0; i < scene.artifacts.size(); ++i) {
            std::ostringstream name;
            name << "artifact_" << std::setw(3) << std::setfill('0') << i << ".ply";
            writeMesh(std::filesystem::path(a.meshes) / name.str(), synth::posedArtifact(scene, i).mesh);
        }
        std::cout << "  meshes: " << scene.artifacts.size() << " -> " << a.meshes << "/artifact_NNN.ply\n";
    }
    if (!a.boardMesh.empty()) {
        synth::BoardMesh board = synth::makeBoardMesh(scene);
        board.mesh.faceLabels = std::move(board.faceArtifact);  // the file's label: the artifact id
        writeMesh(a.boardMesh, board.mesh);
        std::cout << "  board mesh: " << board.mesh.triangles.size() << " faces, label = artifact id -> "
                  << a.boardMesh << "\n";
    }
}

}  // namespace

void addSynthBoardCommand(CLI::App& root) {
    auto args = std::make_shared<BoardArgs>();
    CLI::App* cmd = root.add_subcommand("synth-board", "Make a board scene of synthetic stone tools");
    cmd->add_option("--artifacts", args->artifacts, "Number of tools on the board")->required()->check(CLI::PositiveNumber);
    cmd->add_option("--seed", args->seed, "Random seed (the same seed gives the same scene)")->capture_default_str();
    cmd->add_option("--scene", args->scene, "Output scene file (JSON)")->required();
    cmd->add_option("--meshes", args->meshes, "Also write every posed artifact as DIR/artifact_NNN.ply");
    cmd->add_option("--board-mesh", args->boardMesh, "Also write the whole board as one mesh (label = artifact id)");
    cmd->add_option("--min-gap", args->minGap, "Minimum distance between footprints in mm")->capture_default_str();
    cmd->add_option("--border", args->border, "Minimum distance to the board's edge in mm")->capture_default_str();
    cmd->add_option("--close-pairs", args->closePairs, "Pairs of tools placed --close-gap apart")->capture_default_str();
    cmd->add_option("--close-gap", args->closeGap, "Gap of the close pairs in mm")->capture_default_str();
    cmd->add_option("--types", args->types, "Comma-separated kinds to draw from (default: all): " + synth::toolTypeList());
    cmd->add_option("--min-length", args->minLength, "Shortest tool in mm (0: per type)")->capture_default_str();
    cmd->add_option("--max-length", args->maxLength, "Longest tool in mm (0: per type)")->capture_default_str();
    cmd->add_option("--edge", args->edge, "Target mesh edge length in mm (0: automatic)")->capture_default_str();
    cmd->add_option("--max-faces", args->maxFaces, "Face cap per tool of the automatic resolution")->capture_default_str();
    cmd->callback([args] { run(*args); });
}

}  // namespace lithoscan::cli
