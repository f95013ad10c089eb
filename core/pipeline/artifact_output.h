// Writing the whole-board pipeline's results (issues 6 and 14): per artifact its merged cloud,
// its mesh and a JSON record (through core/io's atomic writer), and its place in a catalogue.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "processing/grouping.h"
#include "processing/pipeline.h"

namespace lithoscan::pipeline {

// artifact-NNN.ply (points, artifact frame, with head ids), artifact-NNN-mesh.ply and
// artifact-NNN.json in `out`.
void writeArtifact(const std::filesystem::path& out, proc::ArtifactOutput& a);
nlohmann::json artifactJson(const proc::ArtifactRecord& r);
nlohmann::json groupingJson(const proc::GroupingResult& g);
nlohmann::json stageSecondsJson(const proc::StageSeconds& s);

// Stores one artifact of the pipeline in the catalogue at `catalogue` (one transaction: the
// artifact if new, a mesh version, its merged cloud, its provenance). The connection is opened
// here, on the calling thread, as Qt SQL requires.
struct CatalogueTarget {
    std::string location, inventoryPattern, collection;
    std::map<int, std::string> inventories;  // typed by the curator, by group id; else the pattern's
    proc::GroupingOptions grouping;
    proc::PipelineOptions pipeline;
    std::filesystem::path session;
    std::string device, firmware, calibrationJson;
};
void storeInCatalogue(const CatalogueTarget& target, const proc::ArtifactOutput& a);

}  // namespace lithoscan::pipeline
