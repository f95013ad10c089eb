#include "processing/pipeline.h"

#include <atomic>
#include <chrono>
#include <memory>

#include <tbb/info.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

namespace lithoscan::proc {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void runStages(const PointCloud& board, const Group& g, const PipelineOptions& o, ArtifactOutput& out) {
    ArtifactRecord& r = out.record;
    const char* stage = "select";
    try {
        auto t = Clock::now();
        PointCloud pts = board.select(g.points);
        r.seconds.select = since(t);

        stage = "merging";
        t = Clock::now();
        PointCloud merged = mergeHeads(pts, o.merge, &r.merge);
        pts = PointCloud{};
        r.seconds.merge = since(t);

        stage = "registration";
        t = Clock::now();
        r.frame = artifactFrame(merged);
        toArtifactFrame(merged, r.frame);
        r.seconds.registration = since(t);

        stage = "reconstruction";
        t = Clock::now();
        ReconstructionReport rr;
        // Reconstruction orients faces towards the heads that saw the points; the heads' view
        // directions are board directions, so it runs on the board-frame points and the mesh is
        // moved to the artifact frame afterwards, like the cloud.
        PointCloud boardFrame = merged.clone();
        toBoardFrame(boardFrame, r.frame);
        IndexedMesh mesh = reconstruct(boardFrame, o.reconstruction, {}, &rr);
        boardFrame = PointCloud{};
        r.layersUsed = rr.layersUsed;
        r.seconds.reconstruct = since(t);

        if (o.fillHoles) {
            stage = "hole filling";
            t = Clock::now();
            const HoleFillingReport hr = fillHoles(mesh, o.holes);
            r.holesFound = hr.holesFound;
            r.holesFilled = hr.holesFilled;
            r.seconds.fillHoles = since(t);
        }
        toArtifactFrame(mesh.vertices, r.frame);
        r.triangles = mesh.triangles.size();
        out.merged = std::move(merged);
        out.mesh = std::move(mesh);
        r.ok = true;
    } catch (const Cancelled&) {
        throw;
    } catch (const std::exception& e) {
        r.ok = false;
        r.error = std::string(stage) + ": " + e.what();
        out.merged = PointCloud{};
        out.mesh = IndexedMesh{};
    }
}

}  // namespace

StageSeconds& StageSeconds::operator+=(const StageSeconds& o) {
    select += o.select;
    merge += o.merge;
    registration += o.registration;
    reconstruct += o.reconstruct;
    fillHoles += o.fillHoles;
    sink += o.sink;
    return *this;
}

PipelineReport processGroups(const PointCloud& board, const GroupingResult& groups, const PipelineOptions& o,
                             const ArtifactSink& sink, const Progress& progress) {
    const auto t0 = Clock::now();
    PipelineReport report;
    const std::size_t n = groups.groups.size();
    report.artifacts.reserve(n);
    const std::size_t threads = static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
    const std::size_t tokens = o.inFlight ? o.inFlight : 2 * threads;
    std::size_t next = 0;
    bool cancelled = false;

    tbb::parallel_pipeline(
        tokens,
        tbb::make_filter<void, ArtifactOutput*>(tbb::filter_mode::serial_in_order,
                                                [&](tbb::flow_control& fc) -> ArtifactOutput* {
                                                    if (next >= n || progress.cancelled()) {
                                                        cancelled = next < n;
                                                        fc.stop();
                                                        return nullptr;
                                                    }
                                                    const Group& g = groups.groups[next++];
                                                    auto* out = new ArtifactOutput;
                                                    out->record.group = g.id;
                                                    out->record.flags = g.describeFlags();
                                                    out->record.boardCentroid = g.centroid;
                                                    out->record.boardBounds = g.bounds;
                                                    return out;
                                                }) &
            tbb::make_filter<ArtifactOutput*, ArtifactOutput*>(
                tbb::filter_mode::parallel,
                [&](ArtifactOutput* out) {
                    std::unique_ptr<ArtifactOutput> guard(out);
                    runStages(board, groups.groups[static_cast<std::size_t>(out->record.group)], o, *out);
                    return guard.release();
                }) &
            tbb::make_filter<ArtifactOutput*, void>(tbb::filter_mode::serial_in_order, [&](ArtifactOutput* out) {
                std::unique_ptr<ArtifactOutput> guard(out);
                if (out->record.ok && sink) {
                    const auto t = Clock::now();
                    try {
                        sink(*out);
                    } catch (const Cancelled&) {
                        throw;
                    } catch (const std::exception& e) {
                        out->record.ok = false;
                        out->record.error = std::string("writing: ") + e.what();
                    }
                    out->record.seconds.sink = since(t);
                } else if (sink) {
                    try {
                        sink(*out);  // the sink records failures too
                    } catch (const Cancelled&) {
                        throw;
                    } catch (const std::exception& e) {
                        out->record.error += std::string("; writing its record failed too: ") + e.what();
                    }
                }
                if (!out->record.ok) ++report.failed;
                report.seconds += out->record.seconds;
                report.artifacts.push_back(std::move(out->record));
                progress.report(static_cast<double>(report.artifacts.size()) / static_cast<double>(std::max<std::size_t>(n, 1)),
                                "processing artifacts");
            }));
    report.wallSeconds = since(t0);
    if (cancelled) throw Cancelled();
    return report;
}

}  // namespace lithoscan::proc
