// One scan session through the whole-board pipeline (issues 6 and 15; seed paper section III):
// the session's profiles to board points (its stored calibration, else the hub's factory one),
// grouping on the glass board, then per artifact merging, registration, reconstruction and hole
// filling in worker threads, each artifact written into the output folder as it comes
// (artifact_output.h) and, when asked, stored in a catalogue, with groups.json and summary.json.
// The one job that `lithoscan-cli process`, `lithoscan-cli demo`, the desktop application and
// the tests start; they differ only in what they show.
#pragma once

#include <filesystem>
#include <functional>

#include <nlohmann/json.hpp>

#include "base/progress.h"
#include "processing/board_points.h"
#include "processing/grouping.h"
#include "processing/pipeline.h"

namespace lithoscan::pipeline {

struct SessionProcessing {
    std::filesystem::path session, out;
    proc::GroupingOptions grouping;
    proc::PipelineOptions pipeline;
    // When set, each artifact is also stored in this catalogue (made if it is a new file) under
    // the inventory number formatInventory(inventoryPattern, group id) gives, in `collection`.
    std::string catalogue, inventoryPattern = "{session}-{n:03}", collection;

    // Each is called once, in this order, from the calling thread; onArtifact in group order
    // after the artifact's files are written.
    std::function<void(const proc::SessionInfo&, const PointCloud& board, bool storedCalibration)> onPoints;
    std::function<void(const proc::GroupingResult&)> onGroups;
    std::function<void(const proc::ArtifactOutput&)> onArtifact;
};
// Progress and cancel of the whole job go through `progress` (its stop token reaches every
// artifact's stages: pipeline.h); one artifact's own progress and cancel through
// job.pipeline.onArtifactProgress and job.pipeline.artifactStop.

struct SessionProcessingResult {
    proc::PipelineReport report;
    nlohmann::json summary;  // what summary.json holds
};

// Throws IoError when the output folder cannot be made or the session cannot be read.
// Throws Cancelled after a cancel; the artifacts stored or written before it stay.
SessionProcessingResult processSession(const SessionProcessing& job, const Progress& progress = {});

}  // namespace lithoscan::pipeline
