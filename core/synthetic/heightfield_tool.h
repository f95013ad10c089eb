// The construction behind makeStoneTool: a closed tool as two height fields over a star-shaped
// outline. With M(x) the mid-surface and n_M its normal, the faces are
//   Top(x)    = M(x) + h_top(x) n_M(x),     Bottom(x) = M(x) - h_bot(x) n_M(x),
//   h_side(x) = S_side(x) * P_side(d(x), x),   S_side = min(1, min_k sigma_k(x)),
// where d is the exact distance to the margin, P a thickness profile that is 0 at the margin
// and the plateau height H far from it, and sigma_k = a_k + (1 - a_k)((u/r1)^2 + (v/r2)^2) the
// bowl of scar k (a concave, conchoidal removal: the tool keeps the fraction a_k of its
// thickness at the bowl's centre). The faces meet only at the margin, so the mesh is closed and
// 2-manifold by construction; the argmin of S labels each face; scar boundaries are ridges.
//
// The sharp profile is P = H g(d / D) with g(u) = (15u - 10u^3 + 3u^5) / 8 (g(1) = 1, g'(1) =
// g''(1) = 0, g''(0) = 0): the face leaves the margin as a straight line of slope s = 15H/8D
// (so the edge angle measured a little inside the margin is the tangent angle), then rises
// smoothly to the plateau. The rounded profile is P = H sqrt(u(2 - u)), u = d / r: a quarter
// ellipse meeting the margin vertically, for cortex and pot rims. Profiles blend along the tool
// axis (AxisBlend), so a scraper's front can be steeper than its sides and a chopper's worked
// end sharp while the rest of the pebble stays rounded.
//
// Meshing: concentric rings rho * outline(t), spaced so that consecutive rings are at most the
// target edge apart in 3D (dense near a rounded rim), with vertex counts that follow the ring's
// perimeter; neighbouring rings are stitched by merging in t, the centre is one vertex, and the
// two faces share the margin ring.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"
#include "synthetic/outline.h"
#include "synthetic/stone_tool.h"

namespace lithoscan::synth {

// m(x, y) = (kxx x^2 + kyy y^2) / 2 + kxy x y: flat, bent (blades) or a pot's wall.
struct MidSurface {
    double kxx = 0, kyy = 0, kxy = 0;

    double height(const Eigen::Vector2d& p) const {
        return 0.5 * (kxx * p.x() * p.x() + kyy * p.y() * p.y()) + kxy * p.x() * p.y();
    }
    Eigen::Vector2d gradient(const Eigen::Vector2d& p) const {
        return {kxx * p.x() + kxy * p.y(), kyy * p.y() + kxy * p.x()};
    }
    Eigen::Vector3d point(const Eigen::Vector2d& p) const { return {p.x(), p.y(), height(p)}; }
    Eigen::Vector3d normal(const Eigen::Vector2d& p) const {
        const Eigen::Vector2d g = gradient(p);
        return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
    }
};

// Weight 0 for x below `from`, 1 from `to` on, smoothstep between: how the "front" variant of a
// profile takes over along the tool's axis. The default never takes over.
struct AxisBlend {
    double from = std::numeric_limits<double>::infinity();
    double to = std::numeric_limits<double>::infinity();

    double weight(double x) const {
        if (x >= to) return 1.0;
        if (x <= from) return 0.0;
        const double u = (x - from) / (to - from);
        return u * u * (3.0 - 2.0 * u);
    }
};

struct SideProfile {
    double height = 1.0;        // H, mm: the plateau height above the mid-surface
    double slope = 0.3;         // margin slope s (tangent of this face's share of the edge angle)
    double frontSlope = 0.3;    // ... where the AxisBlend is 1
    double rounded = 0.0;       // weight of the rounded profile, 0 (sharp) to 1
    double frontRounded = 0.0;  // ... where the AxisBlend is 1
    double rimRadius = 1.0;     // mm, horizontal reach of the rounded profile
};

struct ScarBowl {
    FaceSide side = FaceSide::Top;
    Eigen::Vector2d site{0, 0};    // margin point where the removal started
    Eigen::Vector2d centre{0, 0};  // deepest point of the bowl
    Eigen::Vector2d axis{1, 0};    // unit: the flaking direction (into the tool)
    double reach = 1.0;            // r1, mm along axis to where the bowl meets S = 1
    double halfWidth = 1.0;        // r2, mm across
    double depth = 0.8;            // a: S at the centre

    double sigma(const Eigen::Vector2d& p) const {
        const Eigen::Vector2d q = p - centre;
        const double u = q.dot(axis) / reach;
        const double v = (q.x() * -axis.y() + q.y() * axis.x()) / halfWidth;
        return depth + (1.0 - depth) * (u * u + v * v);
    }
};

enum class WorkingEdge { All, Front, None };

struct HeightfieldDesign {
    Polygon2 outline;  // dense, counter-clockwise, star-shaped about the origin
    MidSurface mid;
    AxisBlend front;
    std::array<SideProfile, 2> sides;  // indexed by FaceSide
    std::vector<ScarBowl> scars;       // label of scars[k] is k + 1 before compaction
    WorkingEdge working = WorkingEdge::All;
};

struct HeightfieldMesh {
    IndexedMesh mesh;  // faceLabels: k + 1 for design.scars[k], 0 where no scar
    std::vector<EdgeAngleSample> margin;
    double targetEdge = 0;
};

struct HeightfieldOptions {
    double targetEdge = 0.5;     // mm, the longest edge aimed for (between rings and along them)
    std::size_t maxFaces = 0;    // 0: no limit
    bool coarsenToFit = true;    // over maxFaces: coarsen the edge (true) or throw InvalidArgument
};

// Meshes the design. Throws InvalidArgument for a design that is not star-shaped about the
// origin or has a non-positive height, slope or rim radius.
HeightfieldMesh buildHeightfieldTool(const HeightfieldDesign& design, const HeightfieldOptions& options);

}  // namespace lithoscan::synth
