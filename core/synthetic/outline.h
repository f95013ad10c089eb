// Closed 2D outlines of the synthetic tools: a smooth curve from a control polygon (periodic
// uniform cubic B-spline, de Boor "A Practical Guide to Splines" ch. IX), radial noise and the
// scallops that flake removals leave on a margin, and resampling by arc length. Outlines are
// star-shaped about the origin, which is what lets heightfield_tool.cpp mesh them with
// concentric rings. All polygons here are closed implicitly (last point joins the first) and
// counter-clockwise.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace lithoscan::synth {

using Polygon2 = std::vector<Eigen::Vector2d>;

// The closed uniform cubic B-spline of a control polygon, samplesPerSpan points per span. The
// curve lies in the convex hull of the control points; a control point given twice pulls the
// curve into a tight (but still smooth) turn, which is how points and tips are made.
Polygon2 closedBSpline(const Polygon2& control, int samplesPerSpan);

double signedArea(const Polygon2& polygon);
double perimeter(const Polygon2& polygon);
Eigen::Vector2d areaCentroid(const Polygon2& polygon);

// True when every ray from `centre` crosses the polygon exactly once: the polar angle of the
// vertices increases strictly and makes one full turn.
bool isStarShaped(const Polygon2& polygon, const Eigen::Vector2d& centre);

// n points spaced equally along the polygon's arc length, the first at the first vertex.
Polygon2 resampleByArcLength(const Polygon2& polygon, std::size_t n);

// The arc-length position (mm from the first vertex) of every vertex, and the total.
std::vector<double> arcLengths(const Polygon2& polygon, double* total = nullptr);

// A scallop: the concave notch a flake removal leaves on the margin, centred at arc length
// `position` (mm), `halfWidth` mm to either side along the margin, `depth` mm deep at its
// centre. The profile is cos^2, so overlapping scallops still give a C1 outline.
struct Scallop {
    double position;
    double halfWidth;
    double depth;
};

// Moves every vertex towards the origin (along its ray, so a star-shaped polygon stays
// star-shaped) by the sum of the scallops at its arc length.
void cutScallops(Polygon2& polygon, const std::vector<Scallop>& scallops);

// Multiplies every vertex's distance from the origin by 1 + sum_k a_k cos(k theta + phi_k) for
// the given harmonics (k = 2, 3, ...): the low-frequency irregularity of a natural outline.
struct Harmonic {
    int order;
    double amplitude;  // relative; keep the sum well below 1
    double phase;      // radians
};
void perturbRadially(Polygon2& polygon, const std::vector<Harmonic>& harmonics);

// The point at arc-length fraction t in [0, 1) of a polygon whose n vertices are equally spaced
// by arc length (as resampleByArcLength makes them): linear between vertices.
Eigen::Vector2d pointAtFraction(const Polygon2& equallySpaced, double t);

}  // namespace lithoscan::synth
