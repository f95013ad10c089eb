// lithoscan-cli reconstruct IN -o OUT: Gopi's triangulation with the paper's layer slicing
// (core/reconstruction), on points from any format of core/io.
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/thread_limit.h"
#include "cli/fill_holes_options.h"
#include "cli/json_stats.h"
#include "io/mesh_io.h"
#include "mesh/mesh_stats.h"
#include "reconstruction/reconstruction.h"

namespace lithoscan::cli {

void addReconstructCommand(CLI::App& root) {
    struct Options {
        std::string in, out, layers = "auto";
        std::size_t k = recon::ReconstructionOptions{}.k;
        float mu = recon::ReconstructionOptions{}.mu;
        int threads = 0;
        bool json = false;
        bool fillHoles = false;
        FillHolesFlags fill;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = root.add_subcommand("reconstruct", "Triangulate a point cloud (Gopi's method with layers for sharp edges)");
    cmd->add_option("IN", opt->in, "Points, or a mesh whose vertices are taken as points")->required()->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", opt->out, "Mesh file to write; its extension picks the format")->required();
    cmd->add_option("--layers", opt->layers, "Separate the two sides of sharp blades: auto, on or off")
        ->check(CLI::IsMember({"auto", "on", "off"}))
        ->capture_default_str();
    cmd->add_option("--k", opt->k, "Neighbours searched per point")->check(CLI::Range(4, 64))->capture_default_str();
    cmd->add_option("--mu", opt->mu, "Sphere of influence radius, in units of the local spacing")
        ->check(CLI::Range(1.1, 10.0))
        ->capture_default_str();
    cmd->add_option("--threads", opt->threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 256));
    cmd->add_flag("--fill-holes", opt->fillHoles, "Fill the holes of the mesh afterwards (see fill-holes)");
    addFillHolesFlags(*cmd, opt->fill, true);
    cmd->add_flag("--json", opt->json, "Print points, triangles, seconds per stage and topology as JSON");
    cmd->callback([opt] {
        const auto limit = limitThreads(opt->threads);
        recon::ReconstructionOptions o;
        o.k = opt->k;
        o.mu = opt->mu;
        o.layers = opt->layers == "on" ? recon::LayerMode::On : opt->layers == "off" ? recon::LayerMode::Off : recon::LayerMode::Automatic;
        const PointCloud cloud = readPointCloud(opt->in);
        recon::ReconstructionReport r;
        IndexedMesh mesh = recon::reconstruct(cloud, o, &r);
        repair::HoleFillingReport filled;
        if (opt->fillHoles) filled = repair::fillHoles(mesh, opt->fill.options());
        writeMesh(opt->out, mesh);
        const MeshStats s = computeMeshStats(mesh);
        if (opt->json) {
            nlohmann::json j = {
                {"input", opt->in},
                {"output", opt->out},
                {"points", r.inputPoints},
                {"points_used", r.usedPoints},
                {"duplicate_points", r.duplicatePoints},
                {"outlier_points", r.outlierPoints},
                {"points_on_no_triangle", r.pointsOnNoTriangle},
                {"points_inserted", r.insertedPoints},
                {"widened_rings", r.widenedRings},
                {"triangles", r.triangles},
                {"mean_spacing_mm", r.meanSpacing},
                {"layers", {{"used", r.layersUsed},
                            {"points", {r.layerPoints[0], r.layerPoints[1]}},
                            {"shared_border_points", r.sharedBorderPoints},
                            {"median_margin_angle_deg", r.medianMarginAngleDegrees},
                            {"sharp_margin_fraction", r.sharpMarginFraction}}},
                {"triangles_by_agreement", {{"three", r.byThree}, {"two", r.byTwo}, {"one", r.byOne}}},
                {"gaps", {{"closed", r.closedGaps},
                          {"left_open_too_long", r.openGapsTooLong},
                          {"left_open_not_simple", r.openGapsNotSimple},
                          {"left_open_not_fitting", r.openGapsNotFitting}}},
                {"seconds", {{"neighbours", r.secondsNeighbours},
                             {"normals", r.secondsNormals},
                             {"layers", r.secondsLayers},
                             {"rings", r.secondsRings},
                             {"assembly", r.secondsAssembly},
                             {"gaps", r.secondsGaps},
                             {"insertion", r.secondsInsertion},
                             {"orientation", r.secondsOrientation},
                             {"total", r.secondsTotal}}},
                {"topology", statsToJson(s)},
            };
            if (opt->fillHoles) j["hole_filling"] = fillReportToJson(filled);
            std::cout << j.dump(2) << "\n";
            return;
        }
        std::cout << "wrote " << opt->out << ": " << r.triangles << " triangles from " << r.usedPoints << " points"
                  << (r.layersUsed ? " (two layers)" : "")
                  << (r.outlierPoints ? "; " + std::to_string(r.outlierPoints) + " outliers left out" : std::string())
                  << " in " << std::fixed << std::setprecision(2)
                  << r.secondsTotal << " s; " << s.boundaryLoops << " open boundary loop"
                  << (s.boundaryLoops == 1 ? "" : "s") << ", " << s.nonManifoldEdges << " non-manifold edges";
        if (opt->fillHoles)
            std::cout << "; " << filled.holesFilled << " of " << filled.holesFound << " holes filled with "
                      << filled.newPoints << " new points";
        std::cout << "\n";
    });
}

}  // namespace lithoscan::cli
