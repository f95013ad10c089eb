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
#include <map>
#include <string>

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
    // Inventory numbers the curator typed, by group id; they take the place of the pattern's.
    std::map<int, std::string> inventories;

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

// A session's points on the board (its stored calibration if it has one, else the hub's
// factory one) and what the session says of itself. Throws IoError when it cannot be read.
struct SessionBoard {
    proc::SessionInfo info;
    PointCloud points;
    bool storedCalibration = false;
};
SessionBoard readSessionBoard(const std::filesystem::path& session);

// The whole job: reads the session, groups its points (job.grouping) and processes every group.
// Throws IoError when the output folder cannot be made or the session cannot be read.
// Throws Cancelled after a cancel; the artifacts stored or written before it stay.
SessionProcessingResult processSession(const SessionProcessing& job, const Progress& progress = {});

// The same from a board already read and a grouping the curator confirmed (edited with
// processing/group_edits.h); job.onPoints and job.onGroups are not called.
SessionProcessingResult processConfirmedGroups(const SessionProcessing& job, const SessionBoard& board,
                                               const proc::GroupingResult& groups, const Progress& progress = {});

}  // namespace lithoscan::pipeline
