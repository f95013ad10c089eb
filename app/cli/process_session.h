// One scan session through the whole-board pipeline (issue 6; seed paper section III): the
// session's profiles to board points (its stored calibration, else the hub's factory one),
// grouping on the glass board, then per artifact merging, registration, reconstruction and hole
// filling in worker threads, each artifact written into the output folder as it comes
// (process_output.h), with groups.json and summary.json. Shared by `process` and `demo`, which
// differ only in what they print.
#pragma once

#include <filesystem>
#include <functional>

#include <nlohmann/json.hpp>

#include "processing/board_points.h"
#include "processing/grouping.h"
#include "processing/pipeline.h"

namespace lithoscan::cli {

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

struct SessionProcessingResult {
    proc::PipelineReport report;
    nlohmann::json summary;  // what summary.json holds
};

// Throws IoError when the output folder cannot be made or the session cannot be read.
SessionProcessingResult processSession(const SessionProcessing& job);

}  // namespace lithoscan::cli
