// Whole-board pipeline (issue 6): a board of N artifacts (default 300) at about 150k merged
// points each, sampled per head synthetically (synthetic/head_sampler.h) and appended to one
// board cloud artifact by artifact (the board is held once), then grouping and the pipeline
// (merge, register, reconstruct, fill holes; results are counted, not written). Prints the
// per-stage times, the total, the peak resident memory and their ratios to the anchors of
// issue 6: 600 s and 4 GB on the 2-core machine. Never pass/fail.
//
//   bench_board_pipeline [--artifacts N] [--points P] [--seed S] [--save-slow DIR] [--save-open DIR]
//
// The five slowest artifacts are listed with their stage times; --save-slow writes their
// merged clouds (artifact frame, head ids) into DIR, to be run again through reconstruct and
// fill-holes on their own; --save-open likewise those whose mesh kept holes open after filling
// (up to 20, as open-GROUP.ply, in the board frame: the CLI then makes the pipeline's mesh).
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <algorithm>
#include <vector>

#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include "io/mesh_io.h"
#include "processing/grouping.h"
#include "processing/pipeline.h"
#include "processing/registration.h"
#include "synthetic/board_scene.h"
#include "synthetic/head_sampler.h"

using namespace lithoscan;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double peakGb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) * 1024.0 / 1e9;
}

double meshArea(const IndexedMesh& m) {
    double a = 0;
    for (const auto& t : m.triangles)
        a += 0.5 * (m.vertices.position(t[1]) - m.vertices.position(t[0])).cross(m.vertices.position(t[2]) - m.vertices.position(t[0])).norm();
    return a;
}

}  // namespace

int main(int argc, char** argv) {
    int artifacts = 300;
    double points = 150000;
    std::uint64_t seed = 1;
    std::string saveSlow, saveOpen;
    for (int i = 1; i < argc; i += 2) {
        const bool hasValue = i + 1 < argc;
        if (hasValue && !std::strcmp(argv[i], "--artifacts")) artifacts = std::atoi(argv[i + 1]);
        else if (hasValue && !std::strcmp(argv[i], "--points")) points = std::atof(argv[i + 1]);
        else if (hasValue && !std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
        else if (hasValue && !std::strcmp(argv[i], "--save-slow")) saveSlow = argv[i + 1];
        else if (hasValue && !std::strcmp(argv[i], "--save-open")) saveOpen = argv[i + 1];
        else {
            std::fprintf(stderr, "usage: bench_board_pipeline [--artifacts N (300)] [--points P (150000)] [--seed S (1)] [--save-slow DIR] [--save-open DIR]\n");
            return std::strcmp(argv[i], "--help") == 0 ? 0 : 2;
        }
    }
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a long run shows where it is
    std::printf("board pipeline: %d artifacts at ~%.0f merged points each, %d threads\n", artifacts, points,
                tbb::info::default_concurrency());
    const auto t0 = Clock::now();
    synth::BoardOptions bo;
    bo.artifacts = artifacts;
    bo.seed = seed;
    bo.closePairs = artifacts >= 10 ? artifacts / 10 : 0;
    bo.targetEdge = 0.8;
    bo.minGap = artifacts > 100 ? 4.0 : 10.0;
    bo.border = 5.0;
    const synth::BoardScene scene = synth::makeBoardScene(bo);
    const double tScene = since(t0);

    // The heads' clouds, made artifact by artifact in batches and appended: one copy of the board.
    auto t = Clock::now();
    PointCloud board;
    board.enableHeads();
    const std::size_t batch = 8;
    for (std::size_t b = 0; b < scene.artifacts.size(); b += batch) {
        const std::size_t e = std::min(scene.artifacts.size(), b + batch);
        std::vector<PointCloud> parts(e - b);
        tbb::parallel_for(b, e, [&](std::size_t i) {
            const auto tool = synth::posedArtifact(scene, i);
            // Measured: the merged cloud holds about area / (1.43 s^2) points.
            synth::HeadSampleOptions ho;
            ho.spacing = std::sqrt(meshArea(tool.mesh) / (1.43 * points));
            // 150k points make the board's smallest tools (20 mm) 0.04 mm apart; the noise keeps
            // the ratio of the reconstruction's quality targets (0.02 mm at 0.2 mm), a sensor as
            // fine as the raster. With 0.02 mm at 0.04 mm the reconstruction leaves up to 200
            // open loops on such a tool (docs/processing.md).
            ho.noise = std::min(0.02, 0.1 * ho.spacing);
            ho.seed = seed * 1000 + i;
            parts[i - b] = synth::sampleHeads(tool.mesh, ho);
        });
        for (auto& p : parts) board.append(p);
        if (e % 50 < batch && e != scene.artifacts.size())
            std::printf("  ... %zu of %zu artifacts sampled, %.0f s\n", e, scene.artifacts.size(), since(t));
    }
    const double tSample = since(t);
    std::printf("  scene %.1f s, head clouds %.1f s: %zu points (%.0f per artifact), peak %.2f GB so far\n", tScene, tSample, board.size(),
                static_cast<double>(board.size()) / artifacts, peakGb());

    const auto tProc = Clock::now();
    const proc::GroupingResult groups = proc::groupArtifacts(board);
    std::printf("  grouping %.1f s: %zu groups of %zu artifacts, %zu flagged\n", groups.seconds, groups.groups.size(), scene.artifacts.size(),
                static_cast<std::size_t>(std::count_if(groups.groups.begin(), groups.groups.end(), [](const auto& g) { return g.flagged(); })));
    std::size_t merged = 0, triangles = 0;
    constexpr std::size_t kSlowest = 5;
    std::vector<std::pair<double, PointCloud>> slowest;  // the slowest artifacts' merged clouds, slowest first
    std::size_t savedOpen = 0;
    const proc::PipelineReport rep = proc::processGroups(board, groups, {}, [&](proc::ArtifactOutput& a) {
        merged += a.record.merge.pointsAfter;
        triangles += a.record.triangles;
        const double sec = a.record.seconds.total();
        if (a.record.seconds.total() > 10.0)
            std::printf("  ... artifact %d took %.1f s (reconstruct %.1f, fill holes %.1f)\n", a.record.group, sec,
                        a.record.seconds.reconstruct, a.record.seconds.fillHoles);
        if (!saveOpen.empty() && a.record.holesFound > a.record.holesFilled && savedOpen < 20) {
            // In the board frame, as the pipeline reconstructs it (the heads' directions orient
            // the normals there): `lithoscan-cli reconstruct` then gives the pipeline's mesh.
            const std::string path = saveOpen + "/open-" + std::to_string(a.record.group) + ".ply";
            PointCloud inBoard = a.merged.clone();
            proc::toBoardFrame(inBoard, a.record.frame);
            writePointCloud(path, inBoard);
            std::printf("    wrote %s (%zu of %zu holes open)\n", path.c_str(), a.record.holesFound - a.record.holesFilled,
                        a.record.holesFound);
            ++savedOpen;
        }
        if (!saveSlow.empty() && (slowest.size() < kSlowest || sec > slowest.back().first)) {
            a.merged.dropNormals();
            slowest.emplace_back(sec, std::move(a.merged));
            std::sort(slowest.begin(), slowest.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
            if (slowest.size() > kSlowest) slowest.pop_back();
        }
    });
    const double tTotal = since(tProc);
    const auto& s = rep.seconds;
    std::printf("  pipeline %.1f s wall: %zu artifacts (%zu failed), %.0f merged points and %.0f triangles per artifact\n", rep.wallSeconds,
                rep.artifacts.size(), rep.failed, static_cast<double>(merged) / std::max<std::size_t>(1, rep.artifacts.size()),
                static_cast<double>(triangles) / std::max<std::size_t>(1, rep.artifacts.size()));
    std::printf("  stage seconds summed over artifacts: select %.1f, merge %.1f, registration %.1f, reconstruct %.1f, fill holes %.1f\n",
                s.select, s.merge, s.registration, s.reconstruct, s.fillHoles);
    // Holes that filling left open (too large, or given up): where a curator would see the
    // surface open.
    std::size_t open = 0, openArtifacts = 0;
    std::string openGroups;
    for (const auto& r : rep.artifacts)
        if (r.holesFound > r.holesFilled) {
            open += r.holesFound - r.holesFilled;
            if (++openArtifacts <= 10) openGroups += " " + std::to_string(r.group);
        }
    std::printf("  holes left open after filling: %zu, in %zu of %zu artifacts%s%s\n", open, openArtifacts, rep.artifacts.size(),
                openArtifacts ? " (groups" : "", openArtifacts ? (openGroups + (openArtifacts > 10 ? " ...)" : ")")).c_str() : "");
    std::vector<const proc::ArtifactRecord*> byTime;
    for (const auto& r : rep.artifacts) byTime.push_back(&r);
    std::sort(byTime.begin(), byTime.end(), [](auto* x, auto* y) { return x->seconds.total() > y->seconds.total(); });
    std::printf("  slowest artifacts (s: merge, reconstruct, fill holes; merged points, holes filled/found):\n");
    for (std::size_t i = 0; i < std::min<std::size_t>(kSlowest, byTime.size()); ++i) {
        const auto& r = *byTime[i];
        std::printf("    group %3d: %.2f s (%.2f, %.2f, %.2f); %zu points, %zu/%zu holes\n", r.group, r.seconds.total(), r.seconds.merge,
                    r.seconds.reconstruct, r.seconds.fillHoles, r.merge.pointsAfter, r.holesFilled, r.holesFound);
    }
    for (std::size_t i = 0; i < slowest.size(); ++i) {
        const std::string path = saveSlow + "/slow-" + std::to_string(i) + ".ply";
        writePointCloud(path, slowest[i].second);
        std::printf("    wrote %s (%.2f s)\n", path.c_str(), slowest[i].first);
    }
    const double peak = peakGb();
    std::printf("  processing (grouping + pipeline) %.1f s = %.3f of 600 s; peak RSS %.2f GB = %.3f of 4 GB\n", tTotal, tTotal / 600.0, peak,
                peak / 4.0);
    if (artifacts != 300)
        std::printf("  extrapolated to 300 artifacts (linear in artifacts): %.0f s = %.2f of 600 s\n", tTotal * 300.0 / artifacts,
                    tTotal * 300.0 / artifacts / 600.0);
    return rep.failed ? 1 : 0;
}
