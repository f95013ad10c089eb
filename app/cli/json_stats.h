// MeshStats as JSON, shared by `stats --json` and the commands that print topology figures.
#pragma once

#include <nlohmann/json.hpp>

#include "mesh/mesh_stats.h"

namespace lithoscan::cli {

inline nlohmann::json statsToJson(const MeshStats& s) {
    return {
        {"vertices", s.vertices},
        {"isolated_vertices", s.isolatedVertices},
        {"faces", s.faces},
        {"edges", s.edges},
        {"boundary_edges", s.boundaryEdges},
        {"boundary_loops", s.boundaryLoops},
        {"non_manifold_edges", s.nonManifoldEdges},
        {"inconsistent_edges", s.inconsistentEdges},
        {"degenerate_faces", s.degenerateFaces},
        {"components", s.components},
        {"closed", s.closed()},
        {"area_mm2", s.area},
        {"volume_mm3", s.volume ? nlohmann::json(*s.volume) : nlohmann::json(nullptr)},
    };
}

}  // namespace lithoscan::cli
