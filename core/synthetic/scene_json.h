// Board scenes as JSON files (format "lithoscan-board-scene", version 1): the board, the
// generator's settings, and per artifact its id, type, seed, size and mesh resolution (enough to
// regenerate it with makeStoneTool), its measured width and thickness, its pose (rotation rows
// and translation, board frame, mm) and its footprint; then the close pairs and their gaps.
// Numbers are written with round-trip precision, so a scene read back rebuilds bit-identical
// posed meshes.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "synthetic/board_scene.h"

namespace lithoscan::synth {

std::string sceneToJson(const BoardScene& scene);
// Parses a scene; `source` names the text in errors. Throws IoError naming the source and the
// byte offset for malformed JSON, and the field (e.g. "artifacts[3].pose.rotation") for a
// missing or ill-typed one.
BoardScene sceneFromJson(std::string_view text, const std::filesystem::path& source = "<scene>");

// Writes through a temporary file beside the target that replaces it only when complete.
void writeBoardScene(const std::filesystem::path& path, const BoardScene& scene);
BoardScene readBoardScene(const std::filesystem::path& path);

}  // namespace lithoscan::synth
