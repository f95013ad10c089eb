// Footprints on the board: convex polygons in the plane of the glass. A tool's footprint is the
// convex hull of its mesh projected onto the board (Andrew's monotone chain, 1979), and the gap
// between two tools is the true distance between their footprints, computed as the distance
// from the origin to the Minkowski difference of the two convex polygons (de Berg et al.,
// "Computational Geometry", sec. 13.3), in O(n + m).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace lithoscan::synth {

using Footprint = std::vector<Eigen::Vector2d>;  // convex, counter-clockwise, no repeated point

// The convex hull of the points; collinear points are dropped.
Footprint convexHull2d(std::vector<Eigen::Vector2d> points);

double footprintArea(const Footprint& polygon);

// 0 when the polygons overlap or touch, otherwise the smallest distance between them.
double footprintDistance(const Footprint& a, const Footprint& b);

// The polygon turned by `angle` radians about the origin and moved by `offset`.
Footprint transformFootprint(const Footprint& polygon, double angle, const Eigen::Vector2d& offset);

}  // namespace lithoscan::synth
