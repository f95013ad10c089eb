// Safety checks around OpenMesh's OM reader. OpenMesh 9 reads an OM file (its own chunked
// binary format, OMFormat.hh: a header with the element counts, then chunks of per-element
// data; since format 2.0 the half-edge connectivity itself) without validating it: a truncated
// or damaged file makes it store out-of-range handles, write past its arrays, or build
// connectivity whose circulators never end. Measured: cutting a valid 2.9 kB file at any byte
// trips OpenMesh's own assertions. So the file is walked first with the reader's exact byte
// accounting, and the mesh it built is checked afterwards, before anyone circulates it.
#pragma once

#include <filesystem>
#include <string_view>

#include "mesh/tri_mesh.h"

namespace lithoscan::io {

// Throws IoError (with the byte offset) unless every chunk lies inside the file, its type is
// one the reader handles, elements exist before data is stored into them, and every
// connectivity index is in range. Files older than format 2.0 are refused.
void checkOmStructure(std::string_view bytes, const std::filesystem::path& path);

// Throws IoError unless the half-edge connectivity is consistent: next is a permutation that
// stays in one face and continues where the previous half-edge ended, faces are triangles,
// and each vertex's half-edge starts at it.
void checkOmTopology(const TriMesh& mesh, const std::filesystem::path& path);

}  // namespace lithoscan::io
