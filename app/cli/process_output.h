// Writing the whole-board pipeline's results (issue 6): per artifact its merged cloud, its mesh
// and a JSON record; groups.json and summary.json for the board. Shared by `process` and `demo`.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "processing/grouping.h"
#include "processing/pipeline.h"

namespace lithoscan::cli {

// artifact-NNN.ply (points, artifact frame, with head ids), artifact-NNN-mesh.ply and
// artifact-NNN.json in `out`.
void writeArtifact(const std::filesystem::path& out, proc::ArtifactOutput& a);
nlohmann::json artifactJson(const proc::ArtifactRecord& r);
nlohmann::json groupingJson(const proc::GroupingResult& g);
nlohmann::json stageSecondsJson(const proc::StageSeconds& s);

}  // namespace lithoscan::cli
