// A fast path for OpenMesh's OM format (issue 14: a 300k-triangle mesh to and from the catalogue
// in at most 0.2 s). OpenMesh's own OMWriter and OMReader stream value by value through
// std::ostream/istream and the importer's virtual calls: 0.13 s each way for 310k faces. The
// layout they write for a TriMesh is fixed (OMWriter.cc, format 2.2): a header, positions,
// optional vertex normals, the half-edge connectivity (next, to-vertex, face per half-edge),
// each vertex's and each face's half-edge, optional face normals, the persistent custom
// properties (for TriMesh: the face label), the end-of-mesh chunk. This file writes exactly those
// bytes from the mesh's arrays and reads that layout straight into the mesh's connectivity.
// Anything else (other properties, status or colour chunks, other files) is left to OpenMesh:
// both functions say when they cannot handle their input. The file format stays OpenMesh's, so
// any OpenMesh program reads what is written here.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "mesh/tri_mesh.h"

namespace lithoscan::io {

// The bytes OpenMesh 9's OM writer writes for `mesh` with Options::Binary (plus VertexNormal and
// FaceNormal when `normals`), the face label included when `labels` and the label property is
// persistent. nullopt when the mesh has something this writer does not reproduce: another
// persistent named property, a big-endian host. Deleted elements are written as live ones, as
// OpenMesh's writer writes them: the caller garbage-collects a copy first (om_io.cpp does).
std::optional<std::string> writeOmFast(const TriMesh& mesh, bool labels, bool normals);

struct OmFastRead {
    bool vertexNormals = false;  // the blob held them (and they were read)
    bool faceNormals = false;
};

// Reads `bytes` into `mesh` (a new, empty TriMesh) when they hold exactly the layout
// writeOmFast writes (with or without normals and labels); nullopt, with `mesh` untouched, for
// any other layout. The bytes must have passed checkOmStructure (om_check.h) first, which
// guarantees every chunk lies inside them and every index is in range; the connectivity it
// builds must still go through checkOmTopology, as OpenMesh's reader's does.
std::optional<OmFastRead> readOmFast(std::string_view bytes, TriMesh& mesh);

}  // namespace lithoscan::io
