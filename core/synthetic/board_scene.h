// Board scenes: many synthetic tools lying on the scanner's glass board, as the seed paper
// scans them (section II: a 1050 x 550 mm board, objects placed so that they do not overlap,
// grouped afterwards by the distance between them). Each tool rests stably on a facet of its
// convex hull (stable_pose.h) with a random turn about the vertical; tools keep a minimum gap
// between their footprints, except chosen close pairs, placed a small given gap apart, which
// test the grouping. A scene stores only how to rebuild each tool (type, seed, size,
// resolution) and its pose, so scene files stay small; the meshes are regenerated on demand.
//
// Board frame: x along the board's 1050 mm, y along its 550 mm, origin at a corner, z = 0 the
// top of the glass, tools at z >= 0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "base/progress.h"
#include "mesh/indexed_mesh.h"
#include "synthetic/footprint.h"
#include "synthetic/stone_tool.h"

namespace lithoscan::synth {

inline constexpr double kBoardWidth = 1050.0;  // mm, x
inline constexpr double kBoardDepth = 550.0;   // mm, y

// board = rotation * tool + translation
struct Pose {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();

    Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
};

struct SceneArtifact {
    int id = 0;
    ToolOptions tool;          // regenerates the artifact exactly (makeStoneTool)
    double width = 0;          // mm, of the tool in its own frame (informative)
    double thickness = 0;
    Pose pose;
    Footprint footprint;       // convex hull of the posed mesh projected on the board
};

struct ClosePair {
    int a = 0, b = 0;  // artifact ids, a < b
    double gap = 0;    // mm, the actual distance between their footprints
};

struct BoardScene {
    double boardWidth = kBoardWidth;
    double boardDepth = kBoardDepth;
    std::uint64_t seed = 0;
    double minGap = 0;
    double border = 0;
    double closeGap = 0;
    std::vector<SceneArtifact> artifacts;  // artifacts[i].id == i
    std::vector<ClosePair> closePairs;
};

struct BoardOptions {
    int artifacts = 20;
    std::uint64_t seed = 1;
    double minGap = 10.0;     // mm between any two footprints (but the close pairs)
    double border = 10.0;     // mm between a footprint and the board's edge
    int closePairs = 0;       // pairs of tools placed closeGap apart
    double closeGap = 2.0;    // mm
    std::vector<ToolType> types;  // kinds to draw from (uniformly); empty: all
    // Length range in mm; 0 uses each type's natural range. Lengths are then shrunk (never
    // below kMinToolLength) until the tools fit the board comfortably.
    double minLength = 0;
    double maxLength = 0;
    double targetEdge = 0;           // mesh resolution of the tools (ToolOptions::targetEdge)
    std::size_t maxFaces = 200000;   // per tool, for the automatic resolution
    double boardWidth = kBoardWidth;
    double boardDepth = kBoardDepth;
    int attemptsPerArtifact = 600;   // placement tries before a tool counts as not fitting
};

// Makes a scene. Deterministic for given options (whatever the thread count). The tools are
// generated at their real resolution for placement, so footprints and poses are exact for the
// meshes posedArtifact() rebuilds. Throws InvalidArgument for inconsistent options and Error
// when the tools cannot all be placed.
BoardScene makeBoardScene(const BoardOptions& options, const Progress& progress = Progress());

// Artifact i rebuilt from its ToolOptions and moved to its pose: mesh, margin samples and scar
// origins in the board frame.
StoneTool posedArtifact(const BoardScene& scene, std::size_t index);

// The whole board as one mesh: faceLabels are the scar labels of each tool, faceArtifact the
// artifact id of each face.
struct BoardMesh {
    IndexedMesh mesh;
    std::vector<std::int32_t> faceArtifact;
};
BoardMesh makeBoardMesh(const BoardScene& scene, const Progress& progress = Progress());

}  // namespace lithoscan::synth
