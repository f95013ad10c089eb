// Grouping the board's points into artifacts (seed paper section III: "we divide the obtained
// point clouds into groups based on each object according to given threshold criteria of the
// distance between the objects").
//
// Method: Euclidean clustering accelerated by a grid. Points closer than `linkDistance` belong
// to one artifact; the grid's cells are linkDistance / sqrt(3) wide, so the points of one cell
// are always linked, and two cells are linked when any pair of their points is. Cells are
// joined by union-find (smallest index as root), so the groups do not depend on the order of
// the work or the thread count. Points on the glass (|z| <= glassBand) take no part in linking,
// so a film of glass reflections cannot join two artifacts; afterwards a glass-band point
// joins a group when it lies inside that group's footprint (the group's points above cover
// its linkDistance-wide raster cell and the eight around it: the contact patch of a tool lying
// on the glass); the others are rejected as glass. Points below the glass band cannot be
// surfaces and are rejected; clusters with fewer than `minPoints` are rejected as stray.
//
// Flags for the curator (who confirms, splits or joins groups):
//   close      another group lies within `closeGap` on the board (x, y: two artifacts laid
//              close together);
//   split      that close neighbour is much smaller (`splitFraction`): perhaps one artifact
//              that the threshold split in two;
//   touching   the group's footprint on the glass has a neck (eroded by `neckErosion` it falls
//              into two or more large parts) or is markedly not convex (its area over its
//              convex hull's below `minSolidity`), as two artifacts that touch are.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/progress.h"
#include "geometry/aabb.h"
#include "geometry/point_cloud.h"

namespace lithoscan::proc {

struct GroupingOptions {
    double linkDistance = 1.2;       // mm: the paper's distance threshold between objects
    std::size_t minPoints = 500;     // smaller clusters are stray points
    double glassBand = 0.1;          // mm: |z| <= this is on the glass; z < -this is impossible, rejected
    double closeGap = 3.0;           // mm: groups nearer than this are flagged as a close pair
    double splitFraction = 0.2;      // a close neighbour with fewer points than this fraction: "split"
    double neckCell = 1.0;           // mm: footprint raster for the touching test
    double neckErosion = 3.0;        // mm eroded from the footprint
    double neckMinFraction = 0.1;    // of the eroded footprint, for a part to count
    double minSolidity = 0.85;       // a footprint less convex than this: touching
};

enum GroupFlag : std::uint32_t {
    kGroupClose = 1u,
    kGroupSplit = 2u,
    kGroupTouching = 4u,
};

struct CloseNeighbor {
    int group = -1;
    double gap = 0;  // mm, nearest points of the two groups
};

struct Group {
    int id = 0;                          // position in GroupingResult::groups
    std::vector<std::uint32_t> points;   // indices into the board cloud, increasing
    Aabb bounds;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    std::uint32_t flags = 0;
    std::vector<CloseNeighbor> close;    // groups within closeGap, nearest first
    int footprintParts = 1;              // parts of the eroded footprint (touching test)
    double solidity = 1;                 // footprint area over its convex hull's (touching test)

    bool flagged() const noexcept { return flags != 0; }
    std::string describeFlags() const;   // "close to group 4 (2.0 mm); touching: 2 parts", "" when none
};

struct GroupingResult {
    std::vector<Group> groups;  // ordered by centroid x, then y
    std::size_t inputPoints = 0;
    std::size_t glassPoints = 0, belowGlassPoints = 0;
    std::size_t strayPoints = 0, strayClusters = 0;
    std::size_t cells = 0;
    double seconds = 0;
};

// Throws InvalidArgument for a non-positive link distance.
GroupingResult groupArtifacts(const PointCloud& board, const GroupingOptions& options = {},
                              const Progress& progress = {});

}  // namespace lithoscan::proc
