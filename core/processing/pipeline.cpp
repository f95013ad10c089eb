#include "processing/pipeline.h"

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <stop_token>

#include <tbb/info.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include "base/stopwatch.h"

namespace lithoscan::proc {

namespace {

// The progress of one artifact: its own callback, stopped by the pipeline's token or its own.
class ArtifactProgress {
public:
    ArtifactProgress(const PipelineOptions& o, const Progress& all, int group) {
        if (o.artifactStop) {
            own_ = o.artifactStop(group);
            // Either token stops the stages: the artifact's source follows both.
            if (all.stopToken().stop_possible())
                linkAll_.emplace(all.stopToken(), [this] { source_.request_stop(); });
            if (own_.stop_possible()) linkOwn_.emplace(own_, [this] { source_.request_stop(); });
        }
        const auto& callback = o.onArtifactProgress;
        progress_ = Progress(
            callback ? Progress::Callback([callback, group](double f, std::string_view s) { callback(group, f, s); }) : Progress::Callback(),
            o.artifactStop ? source_.get_token() : all.stopToken());
    }
    const Progress& progress() const noexcept { return progress_; }
    // True when the artifact alone was cancelled (not the whole pipeline).
    bool cancelledAlone(const Progress& all) const noexcept { return !all.cancelled() && own_.stop_requested(); }

private:
    std::stop_source source_;
    std::stop_token own_;
    std::optional<std::stop_callback<std::function<void()>>> linkAll_, linkOwn_;
    Progress progress_;
};

void runStages(const PointCloud& board, const Group& g, const PipelineOptions& o, const Progress& all, ArtifactOutput& out) {
    ArtifactRecord& r = out.record;
    const ArtifactProgress ap(o, all, g.id);
    const Progress& progress = ap.progress();
    const char* stage = "select";
    try {
        progress.throwIfCancelled();
        Stopwatch t;
        PointCloud pts = board.select(g.points);
        r.seconds.select = t.seconds();

        stage = "merging";
        t.restart();
        PointCloud merged = mergeHeads(pts, o.merge, &r.merge, progress.sub(0.0, 0.1));
        pts = PointCloud{};
        r.seconds.merge = t.seconds();

        stage = "registration";
        t.restart();
        r.frame = artifactFrame(merged);
        toArtifactFrame(merged, r.frame);
        r.seconds.registration = t.seconds();

        stage = "reconstruction";
        t.restart();
        recon::ReconstructionReport rr;
        // Reconstruction orients faces towards the heads that saw the points; the heads' view
        // directions are board directions, so it runs on the board-frame points and the mesh is
        // moved to the artifact frame afterwards, like the cloud.
        PointCloud boardFrame = merged.clone();
        toBoardFrame(boardFrame, r.frame);
        IndexedMesh mesh = recon::reconstruct(boardFrame, o.reconstruction, &rr, progress.sub(0.1, o.fillHoles ? 0.8 : 1.0));
        boardFrame = PointCloud{};
        r.layersUsed = rr.layersUsed;
        r.seconds.reconstruct = t.seconds();

        if (o.fillHoles) {
            stage = "hole filling";
            t.restart();
            const repair::HoleFillingReport hr = repair::fillHoles(mesh, o.holes, progress.sub(0.8, 1.0));
            r.holesFound = hr.holesFound;
            r.holesFilled = hr.holesFilled;
            r.seconds.fillHoles = t.seconds();
        }
        toArtifactFrame(mesh.vertices, r.frame);
        r.triangles = mesh.triangles.size();
        out.merged = std::move(merged);
        out.mesh = std::move(mesh);
        r.ok = true;
        progress.report(1.0, "done");
    } catch (const Cancelled&) {
        // Not rethrown: an exception out of a filter would cancel oneTBB's context, and the
        // nested parallel loops of the other artifacts in flight would then return early
        // without a word, leaving half-made data behind. The last filter drops this artifact
        // when the whole pipeline was cancelled; cancelled alone, it is reported as failed.
        r.ok = false;
        r.error = "cancelled";
        out.merged = PointCloud{};
        out.mesh = IndexedMesh{};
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
    const Stopwatch t0;
    PipelineReport report;
    const std::size_t n = groups.groups.size();
    report.artifacts.reserve(n);
    const std::size_t threads = static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
    const std::size_t tokens = o.inFlight ? o.inFlight : 2 * threads;
    std::size_t next = 0;
    std::atomic<bool> cancelled{false};  // set by the first and the last filter, which may run at once

    tbb::parallel_pipeline(
        tokens,
        tbb::make_filter<void, ArtifactOutput*>(tbb::filter_mode::serial_in_order,
                                                [&](tbb::flow_control& fc) -> ArtifactOutput* {
                                                    if (next >= n || progress.cancelled() || cancelled) {
                                                        if (next < n) cancelled = true;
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
                    runStages(board, groups.groups[static_cast<std::size_t>(out->record.group)], o, progress, *out);
                    return guard.release();
                }) &
            tbb::make_filter<ArtifactOutput*, void>(tbb::filter_mode::serial_in_order, [&](ArtifactOutput* out) {
                std::unique_ptr<ArtifactOutput> guard(out);
                // After a cancel nothing more reaches the sink (artifacts finished meanwhile
                // are dropped with the rest).
                if (progress.cancelled() || cancelled) {
                    cancelled = true;
                    return;
                }
                if (out->record.ok && sink) {
                    const Stopwatch t;
                    try {
                        sink(*out);
                    } catch (const Cancelled&) {
                        cancelled = true;  // the caller stops the job: nothing more starts or is sunk
                        return;
                    } catch (const std::exception& e) {
                        out->record.ok = false;
                        out->record.error = std::string("writing: ") + e.what();
                    }
                    out->record.seconds.sink = t.seconds();
                } else if (sink) {
                    try {
                        sink(*out);  // the sink records failures too
                    } catch (const Cancelled&) {
                        cancelled = true;
                        return;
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
    report.wallSeconds = t0.seconds();
    if (cancelled) throw Cancelled();
    return report;
}

}  // namespace lithoscan::proc
