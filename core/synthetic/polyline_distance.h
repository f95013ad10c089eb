// Exact distance from a point to a closed polyline, accelerated by a uniform grid whose cells
// keep the candidate segments that can be nearest to any point of the cell: the segments within
// d(centre) + 2 * half-diagonal of the cell centre (by the triangle inequality no other segment
// can win). The synthetic tools use it for the distance to the margin, the variable their
// thickness profile is a function of. Distances beyond `cap` are reported as `cap`, which keeps
// the candidate lists of cells deep inside a large outline empty.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "synthetic/outline.h"

namespace lithoscan::synth {

class PolylineDistance {
public:
    // `closed`: the polyline (closed implicitly); `cell`: grid cell size in mm; `cap`: the
    // largest distance of interest.
    PolylineDistance(Polygon2 closed, double cell, double cap);

    // min(cap, distance from p to the polyline).
    double operator()(const Eigen::Vector2d& p) const;

    double cap() const noexcept { return cap_; }

private:
    double bruteForce(const Eigen::Vector2d& p) const;
    double segmentDistance(std::uint32_t segment, const Eigen::Vector2d& p) const;

    Polygon2 points_;
    double cap_;
    double cell_;
    Eigen::Vector2d origin_;
    int nx_ = 0, ny_ = 0;
    std::vector<std::uint32_t> cellStart_;  // CSR: candidates of cell c are [start[c], start[c+1])
    std::vector<std::uint32_t> candidates_;
};

}  // namespace lithoscan::synth
