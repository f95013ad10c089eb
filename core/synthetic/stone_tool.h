// Procedural knapped stone tools with ground truth, for testing every later stage on data whose
// right answer is known (DESIGN.md section 3). A tool is made as a knapper makes one: a blank
// whose flakes are removed one by one, every removal leaving a concave (conchoidal) scar that
// reaches in from the margin; where two scars meet they leave a ridge, where they meet the
// other face they leave the sharp margin. Each face of the mesh carries the id of the scar that
// made it (0 for cortex or the blank's surface), and every margin vertex carries the edge angle
// computed from the analytic surfaces. The objects are those of the seed paper (Figs. 7-12).
//
// Construction (heightfield_tool.h): two height fields over a star-shaped outline that meet at
// the margin; thickness is a function of the exact distance to the margin, so the edge angle
// is the same all along a margin whatever the outline's shape.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mesh/indexed_mesh.h"
#include "synthetic/tool_types.h"

namespace lithoscan::synth {

// The two faces of a tool in its own frame: Top is the upper (dorsal) face, +z; Bottom the
// lower (ventral) face. They meet at the margin.
enum class FaceSide : std::uint8_t { Top = 0, Bottom = 1 };

// Ground truth of the edge at one margin vertex.
struct EdgeAngleSample {
    std::uint32_t vertex = 0;        // index of the margin vertex in StoneTool::mesh
    Eigen::Vector3f position{0, 0, 0};  // that vertex's position (tool frame)
    Eigen::Vector3f tangent{1, 0, 0};   // unit tangent of the margin, counter-clockwise from +z
    // Degrees between the tangents of the two faces in the plane normal to the margin, from
    // the analytic surfaces (not the mesh). 180 where a face meets the margin rounded.
    float angleDeg = 180.0f;
    bool sharp = false;        // angleDeg < 180: the faces meet in a crease
    bool workingEdge = false;  // on the part of the margin the type's edge-angle range describes
};

// One flake removal.
struct ScarInfo {
    std::int32_t label = 0;             // face label of the scar's faces (1..N)
    FaceSide side = FaceSide::Top;
    Eigen::Vector3f origin{0, 0, 0};    // a point on the margin where the removal started
    Eigen::Vector3f direction{1, 0, 0};  // unit, horizontal, into the tool: the flaking direction
    float reach = 0;      // mm the scar extends from its centre along `direction`
    float halfWidth = 0;  // mm it extends across
    float depth = 0;      // relative thickness left at its deepest point (0..1)
};

struct ToolOptions {
    ToolType type = ToolType::Arrowhead;
    std::uint64_t seed = 1;
    // Length of the tool in mm (its extent along x), in [kMinToolLength, kMaxToolLength];
    // 0 draws one from the type's natural range (tool_types.h) with the seed.
    double length = 0.0;
    // Target mesh edge length in mm; 0 chooses min(0.5, length / 50) and coarsens it until
    // the mesh has at most maxFaces faces. An explicit value is used as given.
    double targetEdge = 0.0;
    std::size_t maxFaces = 200000;  // cap of the automatic resolution
};

struct StoneTool {
    ToolType type = ToolType::Arrowhead;
    std::uint64_t seed = 0;
    double length = 0;     // mm, extents of the mesh along x, y and z of the tool frame
    double width = 0;
    double thickness = 0;
    double targetEdge = 0;  // mm, the resolution the mesh was made at
    // Closed, 2-manifold, oriented outward (counter-clockwise seen from outside), genus 0.
    // Tool frame: x along the length (tip or distal end towards +x), y across, the margin near
    // z = 0 with the Top face above it. faceLabels: kLabelNone (0) for cortex or the blank's
    // surface, 1..N for the scars.
    IndexedMesh mesh;
    std::vector<EdgeAngleSample> margin;  // one per margin vertex, in order around the outline
    std::vector<ScarInfo> scars;          // scars[i].label == i + 1; only scars that own faces

    int scarCount() const noexcept { return static_cast<int>(scars.size()); }
};

// Makes the tool `options` describe. The same options always give the same tool; the shape
// does not depend on the resolution (only its sampling does). Throws InvalidArgument for a
// length outside [kMinToolLength, kMaxToolLength] or a negative or absurdly fine targetEdge.
StoneTool makeStoneTool(const ToolOptions& options);

// The length makeStoneTool draws when options.length is 0.
double defaultToolLength(ToolType type, std::uint64_t seed);

// min and max of angleDeg over the samples with workingEdge set; {0, 0} when there is none.
std::pair<double, double> workingEdgeAngleRange(const StoneTool& tool);

}  // namespace lithoscan::synth
