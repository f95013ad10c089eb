// lithoscan-cli process --session DIR --out DIR: the whole-board pipeline (issue 6; seed paper
// section III; process_session.h): grouping on the glass board, then per artifact merging,
// registration, reconstruction and hole filling in worker threads; per artifact its cloud, mesh
// and JSON record. Exit 3 when some artifacts failed (the others are written).
#include <iomanip>
#include <iostream>
#include <memory>


#include "cli/command.h"
#include "cli/thread_limit.h"
#include "pipeline/session_job.h"

namespace lithoscan::cli {

void addProcessCommand(CLI::App& root) {
    struct Options {
        std::string session, out, catalogue, inventoryPattern = "{session}-{n:03}", collection;
        int threads = 0;
        bool json = false, noFill = false;
        proc::GroupingOptions grouping;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = root.add_subcommand("process", "Group a scanned board into artifacts and make each one's merged cloud and mesh");
    cmd->add_option("--session", opt->session, "The scan session folder (lithoscan-cli scan)")->required()->check(CLI::ExistingDirectory);
    cmd->add_option("--out", opt->out, "Folder for the artifacts' clouds, meshes and records")->required();
    cmd->add_option("--threads", opt->threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 256));
    cmd->add_option("--link", opt->grouping.linkDistance, "Points closer than this (mm) belong to one artifact")
        ->check(CLI::Range(0.05, 50.0))->capture_default_str();
    cmd->add_option("--min-points", opt->grouping.minPoints, "Smaller groups are stray points")->capture_default_str();
    cmd->add_flag("--no-fill-holes", opt->noFill, "Leave the meshes' holes open");
    cmd->add_option("--catalogue", opt->catalogue, "Also store each artifact in this catalogue (.lithocat, made if new, or postgresql://...)");
    cmd->add_option("--inventory-pattern", opt->inventoryPattern, "Inventory numbers in the catalogue: {n} or {n:04} is the group, "
                                                                  "{session} the session folder's name")
        ->capture_default_str();
    cmd->add_option("--collection", opt->collection, "The catalogue collection the artifacts go into");
    cmd->add_flag("--json", opt->json, "Print the grouping and every artifact's record as JSON");
    cmd->callback([opt] {
        const auto limit = limitThreads(opt->threads);
        pipeline::SessionProcessing job;
        job.session = opt->session;
        job.out = opt->out;
        job.grouping = opt->grouping;
        job.pipeline.fillHoles = !opt->noFill;
        job.catalogue = opt->catalogue;
        job.inventoryPattern = opt->inventoryPattern;
        job.collection = opt->collection;
        if (!opt->json) {
            job.onPoints = [&](const proc::SessionInfo& info, const PointCloud& board, bool stored) {
                std::cout << "session " << opt->session << ": " << info.profiles << " profiles, " << board.size() << " points ("
                          << (stored ? "calibration.json" : "the hub's factory calibration: run `lithoscan-cli calibrate` for better")
                          << ")" << (info.complete ? "" : "; the scan is not complete") << "\n";
            };
            job.onGroups = [](const proc::GroupingResult& groups) {
                std::cout << "grouping: " << groups.groups.size() << " artifacts, " << groups.glassPoints << " glass and "
                          << groups.strayPoints << " stray points rejected (" << std::fixed << std::setprecision(2) << groups.seconds
                          << " s)\n";
                for (const auto& g : groups.groups)
                    if (g.flagged()) std::cout << "  group " << g.id << ": " << g.describeFlags() << "  (please confirm)\n";
            };
            job.onArtifact = [](const proc::ArtifactOutput& a) {
                const auto& r = a.record;
                std::cout << "  artifact " << std::setw(3) << r.group << " at (" << std::setprecision(1) << r.boardCentroid.x() << ", "
                          << r.boardCentroid.y() << "): ";
                if (!r.ok) {
                    std::cout << "FAILED: " << r.error << "\n";
                } else {
                    std::cout << r.merge.pointsBefore << " -> " << r.merge.pointsAfter << " points, " << r.triangles << " triangles, "
                              << r.holesFilled << "/" << r.holesFound << " holes filled, " << std::setprecision(2)
                              << r.seconds.total() << " s\n";
                }
            };
        }
        const pipeline::SessionProcessingResult result = pipeline::processSession(job);
        const auto& s = result.summary["seconds"];
        if (opt->json) {
            std::cout << result.summary.dump(2) << "\n";
        } else {
            std::cout << "processed " << result.report.artifacts.size() - result.report.failed << " of "
                      << result.report.artifacts.size() << " artifacts in " << std::setprecision(1) << s["total"].get<double>()
                      << " s (points " << s["points"].get<double>() << " s, grouping " << s["grouping"].get<double>()
                      << " s, pipeline " << s["pipeline_wall"].get<double>() << " s) -> " << opt->out << "\n";
        }
        if (result.report.failed) throw ExitCode{3};
    });
}

}  // namespace lithoscan::cli
