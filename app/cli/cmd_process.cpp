// lithoscan-cli process --session DIR --out DIR: the whole-board pipeline (issue 6; seed paper
// section III): the session's profiles to board points with the stored head calibration, grouping
// on the glass board, then per artifact merging, registration, reconstruction and hole filling
// in worker threads; per artifact its cloud, mesh and JSON record. Exit 3 when some artifacts
// failed (the others are written).
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "base/error.h"
#include "cli/command.h"
#include "cli/process_output.h"
#include "processing/board_points.h"
#include "processing/pipeline.h"

namespace lithoscan::cli {

void addProcessCommand(CLI::App& root) {
    struct Options {
        std::string session, out;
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
    cmd->add_flag("--json", opt->json, "Print the grouping and every artifact's record as JSON");
    cmd->callback([opt] {
        namespace fs = std::filesystem;
        std::unique_ptr<tbb::global_control> limit;
        if (opt->threads > 0)
            limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                          static_cast<std::size_t>(opt->threads));
        std::error_code ec;
        fs::create_directories(opt->out, ec);
        if (ec) throw IoError(opt->out, "cannot create the output folder: " + ec.message());
        const auto t0 = std::chrono::steady_clock::now();
        proc::SessionInfo info;
        bool stored = false;
        const PointCloud board = proc::sessionBoardPoints(opt->session, {}, &info, &stored);
        const double tPoints = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!opt->json) {
            std::cout << "session " << opt->session << ": " << info.profiles << " profiles, " << board.size() << " points ("
                      << (stored ? "calibration.json" : "the hub's factory calibration: run `lithoscan-cli calibrate` for better")
                      << ")" << (info.complete ? "" : "; the scan is not complete") << "\n";
        }
        const proc::GroupingResult groups = proc::groupArtifacts(board, opt->grouping);
        {
            std::ofstream f(fs::path(opt->out) / "groups.json");
            f << groupingJson(groups).dump(2) << "\n";
        }
        if (!opt->json) {
            std::cout << "grouping: " << groups.groups.size() << " artifacts, " << groups.glassPoints << " glass and "
                      << groups.strayPoints << " stray points rejected (" << std::fixed << std::setprecision(2) << groups.seconds << " s)\n";
            for (const auto& g : groups.groups)
                if (g.flagged()) std::cout << "  group " << g.id << ": " << g.describeFlags() << "  (please confirm)\n";
        }
        proc::PipelineOptions po;
        po.fillHoles = !opt->noFill;
        const fs::path out = opt->out;
        const proc::PipelineReport rep = proc::processGroups(board, groups, po, [&](proc::ArtifactOutput& a) {
            writeArtifact(out, a);
            if (!opt->json) {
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
            }
        });
        const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        nlohmann::json summary = {{"session", opt->session},
                                  {"calibration", stored ? "calibration.json" : "factory"},
                                  {"points", board.size()},
                                  {"artifacts", rep.artifacts.size()},
                                  {"failed", rep.failed},
                                  {"seconds", {{"points", tPoints},
                                               {"grouping", groups.seconds},
                                               {"pipeline_wall", rep.wallSeconds},
                                               {"stages", stageSecondsJson(rep.seconds)},
                                               {"total", total}}}};
        {
            std::ofstream f(fs::path(opt->out) / "summary.json");
            f << summary.dump(2) << "\n";
        }
        if (opt->json) {
            nlohmann::json arts = nlohmann::json::array();
            for (const auto& r : rep.artifacts) arts.push_back(artifactJson(r));
            summary["grouping"] = groupingJson(groups);
            summary["artifact_records"] = arts;
            std::cout << summary.dump(2) << "\n";
        } else {
            std::cout << "processed " << rep.artifacts.size() - rep.failed << " of " << rep.artifacts.size() << " artifacts in "
                      << std::setprecision(1) << total << " s (points " << tPoints << " s, grouping " << groups.seconds
                      << " s, pipeline " << rep.wallSeconds << " s) -> " << opt->out << "\n";
        }
        if (rep.failed) throw ExitCode{3};
    });
}

}  // namespace lithoscan::cli
