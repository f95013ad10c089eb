// lithoscan-cli fill-holes IN -o OUT: the seed paper's hole filling (section V, core/repair) on a
// mesh from any format of core/io; --json prints the figures of the paper's Table 2.
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/thread_limit.h"
#include "cli/fill_holes_options.h"
#include "cli/json_stats.h"
#include "io/mesh_io.h"
#include "mesh/mesh_stats.h"
#include "repair/fill_holes.h"

namespace lithoscan::cli {

void addFillHolesCommand(CLI::App& root) {
    struct Options {
        std::string in, out;
        FillHolesFlags flags;
        int threads = 0;
        bool json = false;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = root.add_subcommand("fill-holes", "Fill the holes of a mesh (vertex coupling, smoothing, optional fairing)");
    cmd->add_option("IN", opt->in, "Mesh file")->required()->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", opt->out, "Mesh file to write; its extension picks the format")->required();
    addFillHolesFlags(*cmd, opt->flags, false);
    cmd->add_option("--threads", opt->threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 256));
    cmd->add_flag("--json", opt->json, "Print holes found and filled, new points and triangles, seconds and topology as JSON");
    cmd->callback([opt] {
        const auto limit = limitThreads(opt->threads);
        IndexedMesh mesh = readMesh(opt->in);
        const repair::HoleFillingReport r = repair::fillHoles(mesh, opt->flags.options());
        writeMesh(opt->out, mesh);
        const MeshStats s = computeMeshStats(mesh);
        if (opt->json) {
            nlohmann::json j = fillReportToJson(r);
            j["input"] = opt->in;
            j["output"] = opt->out;
            j["topology"] = statsToJson(s);
            std::cout << j.dump(2) << "\n";
            return;
        }
        std::cout << "wrote " << opt->out << ": " << r.holesFilled << " of " << r.holesFound << " holes filled ("
                  << r.holesTooLarge << " over the limit) with " << r.newPoints << " new points and " << r.newTriangles
                  << " new triangles in " << std::fixed << std::setprecision(3) << r.seconds << " s; "
                  << s.boundaryLoops << " open boundary loop" << (s.boundaryLoops == 1 ? "" : "s") << "\n";
    });
}

}  // namespace lithoscan::cli
