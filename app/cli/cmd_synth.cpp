// lithoscan-cli synth: one synthetic knapped stone tool (core/synthetic/stone_tool.h), written
// as a labelled mesh, optionally with a simulated scan of it (scan_sampler.h) and the ground
// truth of its margin (edge angle per margin vertex) as CSV.
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "base/error.h"
#include "cli/command.h"
#include "io/mesh_io.h"
#include "synthetic/random.h"
#include "synthetic/scan_sampler.h"
#include "synthetic/stone_tool.h"

namespace lithoscan::cli {
namespace {

struct SynthArgs {
    std::string type;
    std::uint64_t seed = 1;
    std::string mesh;
    double length = 0.0;
    double edge = 0.0;
    std::size_t maxFaces = 200000;
    std::string points;
    double spacing = 0.2;
    double noise = 0.0;
    double dropout = 0.0;
    double dropoutRadius = 0.0;
    std::string edges;
};

void writeMarginCsv(const std::string& path, const synth::StoneTool& tool) {
    std::ofstream out(path);
    if (!out) throw IoError(path, "cannot open for writing");
    out << "vertex,x,y,z,tx,ty,tz,angle_deg,sharp,working_edge\n" << std::setprecision(9);
    for (const synth::EdgeAngleSample& s : tool.margin) {
        out << s.vertex << ',' << s.position.x() << ',' << s.position.y() << ',' << s.position.z() << ','
            << s.tangent.x() << ',' << s.tangent.y() << ',' << s.tangent.z() << ',' << s.angleDeg << ','
            << (s.sharp ? 1 : 0) << ',' << (s.workingEdge ? 1 : 0) << '\n';
    }
    if (!out) throw IoError(path, "write failed");
}

void run(const SynthArgs& a) {
    const auto type = synth::parseToolType(a.type);
    if (!type) throw InvalidArgument("unknown tool type '" + a.type + "' (known: " + synth::toolTypeList() + ")");
    synth::ToolOptions options;
    options.type = *type;
    options.seed = a.seed;
    options.length = a.length;
    options.targetEdge = a.edge;
    options.maxFaces = a.maxFaces;
    const synth::StoneTool tool = synth::makeStoneTool(options);
    writeMesh(a.mesh, tool.mesh);

    int top = 0, bottom = 0;
    for (const synth::ScarInfo& s : tool.scars) (s.side == synth::FaceSide::Top ? top : bottom)++;
    const synth::ToolTypeTraits& traits = synth::toolTypeTraits(*type);
    std::cout << std::fixed << std::setprecision(1);
    std::cout << "synth: " << synth::toolTypeName(tool.type) << ", seed " << tool.seed << "\n";
    std::cout << "  size: " << tool.length << " x " << tool.width << " x " << tool.thickness
              << " mm (length x width x thickness)\n";
    std::cout << "  mesh: " << tool.mesh.vertices.size() << " vertices, " << tool.mesh.triangles.size()
              << " faces, edge " << std::setprecision(2) << tool.targetEdge << " mm -> " << a.mesh << "\n"
              << std::setprecision(1);
    std::cout << "  scars: " << tool.scarCount() << " (top " << top << ", bottom " << bottom << ")\n";
    const auto [lo, hi] = synth::workingEdgeAngleRange(tool);
    std::size_t working = 0;
    for (const auto& s : tool.margin) working += s.workingEdge ? 1 : 0;
    if (working > 0) {
        std::cout << "  edge angle: " << lo << " - " << hi << " deg on " << working << " of " << tool.margin.size()
                  << " margin vertices (working edge; type range " << traits.minEdgeAngle << " - "
                  << traits.maxEdgeAngle << ")\n";
    } else {
        std::cout << "  edge angle: no sharp edge (rounded rim, " << tool.margin.size() << " margin vertices)\n";
    }
    if (!a.edges.empty()) {
        writeMarginCsv(a.edges, tool);
        std::cout << "  margin ground truth -> " << a.edges << "\n";
    }
    if (!a.points.empty()) {
        synth::SampleOptions sampling;
        sampling.spacing = a.spacing;
        sampling.noise = a.noise;
        sampling.dropout = a.dropout;
        sampling.dropoutRadius = a.dropoutRadius;
        sampling.seed = synth::deriveSeed(a.seed, 0x5ca9);  // the scan has its own stream
        const synth::SampledCloud scan = synth::sampleScan(tool.mesh, sampling);
        writePointCloud(a.points, scan.cloud);
        std::cout << "  points: " << scan.cloud.size() << " at " << std::setprecision(3) << a.spacing
                  << " mm spacing, noise " << a.noise << " mm, " << scan.droppedPoints << " dropped -> " << a.points
                  << "\n";
    }
}

}  // namespace

void addSynthCommand(CLI::App& root) {
    auto args = std::make_shared<SynthArgs>();
    CLI::App* cmd = root.add_subcommand("synth", "Make a synthetic knapped stone tool with ground truth");
    cmd->add_option("--type", args->type, "Kind of tool: " + synth::toolTypeList())->required();
    cmd->add_option("--seed", args->seed, "Random seed (the same seed gives the same tool)")->capture_default_str();
    cmd->add_option("--mesh", args->mesh, "Output mesh (PLY keeps the per-face scar labels)")->required();
    cmd->add_option("--length", args->length, "Length in mm, 15-150 (0: drawn from the type's range)")
        ->capture_default_str();
    cmd->add_option("--edge", args->edge, "Target mesh edge length in mm (0: automatic)")->capture_default_str();
    cmd->add_option("--max-faces", args->maxFaces, "Face cap of the automatic resolution")->capture_default_str();
    cmd->add_option("--edges", args->edges, "Write the margin's ground truth (edge angle per vertex) as CSV");
    cmd->add_option("--points", args->points, "Also write a simulated scan of the tool as a point cloud");
    cmd->add_option("--spacing", args->spacing, "Scan point spacing in mm")->capture_default_str();
    cmd->add_option("--noise", args->noise, "Scan noise (standard deviation along the normal) in mm")
        ->capture_default_str();
    cmd->add_option("--dropout", args->dropout, "Fraction of scan points lost, 0-1")->capture_default_str();
    cmd->add_option("--dropout-radius", args->dropoutRadius, "Lose points in patches of this radius (mm); 0: singly")
        ->capture_default_str();
    cmd->callback([args] { run(*args); });
}

}  // namespace lithoscan::cli
