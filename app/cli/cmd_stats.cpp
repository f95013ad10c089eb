// lithoscan-cli stats IN [--json]: topology and size figures of a mesh (mesh_stats.h).
#include <iomanip>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/json_stats.h"
#include "io/mesh_io.h"
#include "mesh/mesh_stats.h"

namespace lithoscan::cli {

void addStatsCommand(CLI::App& root) {
    struct Options {
        std::string in;
        bool json = false;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = root.add_subcommand("stats", "Print vertices, faces, edges, holes, faults, area and volume of a mesh");
    cmd->add_option("IN", opt->in, "Mesh or point file")->required()->check(CLI::ExistingFile);
    cmd->add_flag("--json", opt->json, "Print one JSON object instead of a table");
    cmd->callback([opt] {
        const IndexedMesh mesh = readMesh(opt->in);
        const MeshStats s = computeMeshStats(mesh);
        const Aabb box = mesh.vertices.bounds();
        const Eigen::Vector3f size = box.size();
        if (opt->json) {
            nlohmann::json j = statsToJson(s);
            j["file"] = opt->in;
            j["size_mm"] = {size.x(), size.y(), size.z()};
            std::cout << j.dump(2) << "\n";
            return;
        }
        auto row = [](const char* name, const auto& value) {
            std::cout << std::left << std::setw(22) << name << value << "\n";
        };
        row("file", opt->in);
        row("vertices", s.vertices);
        row("isolated vertices", s.isolatedVertices);
        row("faces", s.faces);
        row("edges", s.edges);
        row("boundary edges", s.boundaryEdges);
        row("boundary loops", s.boundaryLoops);
        row("non-manifold edges", s.nonManifoldEdges);
        row("inconsistent edges", s.inconsistentEdges);
        row("degenerate faces", s.degenerateFaces);
        row("components", s.components);
        row("closed", s.closed() ? "yes" : "no");
        std::cout << std::fixed << std::setprecision(3);
        row("area (mm^2)", s.area);
        if (s.volume) row("volume (mm^3)", *s.volume);
        else row("volume (mm^3)", "- (not closed)");
        std::cout << std::left << std::setw(22) << "size (mm)" << size.x() << " x " << size.y() << " x " << size.z()
                  << "\n";
    });
}

}  // namespace lithoscan::cli
