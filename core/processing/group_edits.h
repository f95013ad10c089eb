// The curator's corrections to the grouping (seed paper section III: the threshold groups the
// board's points "according to given threshold criteria"; where two tools touch or one is split
// the curator decides): merge groups, split one along a lasso drawn on the board, exclude
// groups (a label card, a tool to scan again). Each edit returns a new GroupingResult whose
// groups keep their order, with ids renumbered to their positions and close-neighbour lists
// following them; an edited group's flags are cleared, since the curator has looked at it.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "geometry/point_cloud.h"
#include "processing/grouping.h"

namespace lithoscan::proc {

// The groups `ids` become one, in the place of the first of them. Throws InvalidArgument for
// fewer than two ids or an id out of range.
GroupingResult mergeGroups(const GroupingResult& groups, const PointCloud& board, std::vector<int> ids);

// The points of group `id` inside `lasso` (a closed polygon in board x, y, mm) become a new
// group just after it. Throws InvalidArgument when the lasso holds none of its points or all.
GroupingResult splitGroup(const GroupingResult& groups, const PointCloud& board, int id,
                          std::span<const Eigen::Vector2d> lasso);

// The groups `ids` leave the grouping (their points count as stray). Throws InvalidArgument for
// an id out of range.
GroupingResult excludeGroups(const GroupingResult& groups, std::vector<int> ids);

// Is (x, y) inside the polygon (even-odd rule)?
bool insidePolygon(std::span<const Eigen::Vector2d> polygon, double x, double y) noexcept;

}  // namespace lithoscan::proc
