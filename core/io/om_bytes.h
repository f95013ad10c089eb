// OpenMesh's OM format in memory rather than in a file: the catalogue stores each mesh version
// as an OM blob (issue 14), with every persistent property (the face labels among them). The
// bytes are checked as strictly as a file's (om_check.h), since a damaged blob would otherwise
// trip OpenMesh's assertions.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "io/mesh_io.h"

namespace lithoscan::io {

// Binary OM; options.writeNormals and writeLabels as for files.
std::string writeOmBytes(const TriMesh& mesh, const WriteOptions& options = {});
// IoError naming `name` (e.g. "mesh 3 of artifact 2026-LS-0001") and the byte offset of the fault.
TriMesh readOmBytes(std::string_view bytes, const std::filesystem::path& name);

}  // namespace lithoscan::io
