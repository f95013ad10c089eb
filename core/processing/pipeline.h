// The whole-board pipeline (issue 6; seed paper section III): the board's groups, one artifact
// at a time, through registration to the artifact's frame, the paper's merging, surface
// reconstruction (core/reconstruction) and hole filling (core/repair), in worker threads.
//
// Streaming: a oneTBB parallel_pipeline with a bounded number of artifacts in flight
// (`inFlight`): an artifact's points are copied out of the board only when a token is free, and
// its cloud and mesh are handed to the sink (which writes them) and freed before the next
// takes the token, so memory is the board plus a few artifacts, whatever the board's size.
// The sink sees the artifacts in group order, one at a time, so files and reports do not
// depend on the thread count. A failure on one artifact (an Error or any std::exception of its
// stages or of the sink) is recorded in its record and the others go on.
//
// Cancelling: every stage of every artifact (merging, reconstruction, hole filling) checks the
// stop token of `progress`, so a cancel stops the artifacts in flight within their current step
// (well under a second) and then throws Cancelled; no artifact reaches the sink after it. One
// artifact alone is cancelled through `artifactStop`: it is recorded as failed with the error
// "cancelled" and the others go on.
#pragma once

#include <cstddef>
#include <functional>
#include <stop_token>
#include <string_view>
#include <string>
#include <vector>

#include "base/progress.h"
#include "geometry/point_cloud.h"
#include "mesh/indexed_mesh.h"
#include "processing/grouping.h"
#include "processing/merging.h"
#include "processing/registration.h"
#include "reconstruction/reconstruction.h"
#include "repair/fill_holes.h"

namespace lithoscan::proc {

struct PipelineOptions {
    MergeOptions merge;
    recon::ReconstructionOptions reconstruction;
    bool fillHoles = true;
    repair::HoleFillingOptions holes;
    std::size_t inFlight = 0;  // artifacts held at once; 0: twice the worker threads

    // Each artifact's progress through its stages (fraction 0..1 of that artifact and the stage's
    // name), called from the worker thread that runs it; for the GUI's queue.
    std::function<void(int group, double fraction, std::string_view stage)> onArtifactProgress;
    // A stop token of the artifact's own (for "cancel this one"); none when empty.
    std::function<std::stop_token(int group)> artifactStop;
};

struct StageSeconds {
    double select = 0, merge = 0, registration = 0, reconstruct = 0, fillHoles = 0, sink = 0;
    double total() const { return select + merge + registration + reconstruct + fillHoles + sink; }
    StageSeconds& operator+=(const StageSeconds& o);
};

struct ArtifactRecord {
    int group = 0;
    std::string flags;                 // the grouping's flags for the curator, "" when none
    Eigen::Vector3d boardCentroid = Eigen::Vector3d::Zero();
    Aabb boardBounds;
    ArtifactFrame frame;               // board = frame.rotation * artifact + frame.origin
    MergeReport merge;
    std::size_t triangles = 0, holesFound = 0, holesFilled = 0;
    bool layersUsed = false;
    StageSeconds seconds;
    bool ok = false;
    std::string error;                 // when !ok: the stage and what went wrong
};

// What the sink receives: the cloud and the mesh in the artifact's frame.
struct ArtifactOutput {
    ArtifactRecord record;
    PointCloud merged;
    IndexedMesh mesh;
};
// Called in group order, one artifact at a time; the time it takes counts as the "sink" stage
// (the caller's writing). It may set record.error by throwing.
using ArtifactSink = std::function<void(ArtifactOutput&)>;

struct PipelineReport {
    std::vector<ArtifactRecord> artifacts;  // in group order
    std::size_t failed = 0;
    StageSeconds seconds;                   // sums over artifacts (CPU-side; they overlap in time)
    double wallSeconds = 0;
};

PipelineReport processGroups(const PointCloud& board, const GroupingResult& groups, const PipelineOptions& options,
                             const ArtifactSink& sink, const Progress& progress = {});

}  // namespace lithoscan::proc
