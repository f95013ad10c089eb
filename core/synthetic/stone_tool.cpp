#include "synthetic/stone_tool.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"
#include "synthetic/heightfield_tool.h"
#include "synthetic/random.h"
#include "synthetic/tool_designs.h"

namespace lithoscan::synth {
namespace {

constexpr double kAutoEdge = 0.5;         // mm, the automatic resolution of small tools
constexpr double kFinestEdge = 0.01;      // mm, below this a mesh would not fit in memory
constexpr std::size_t kHardFaceLimit = 50'000'000;

// Labels k + 1 of the design's scars -> 1..N in the design's order, for the scars that own at
// least one face; the ground-truth description of each.
std::vector<ScarInfo> compactLabels(const HeightfieldDesign& design, IndexedMesh& mesh) {
    std::vector<std::int32_t> remap(design.scars.size() + 1, 0);
    for (std::int32_t l : mesh.faceLabels) {
        if (l > 0) remap[static_cast<std::size_t>(l)] = 1;
    }
    std::vector<ScarInfo> scars;
    for (std::size_t k = 0; k < design.scars.size(); ++k) {
        if (!remap[k + 1]) continue;
        const ScarBowl& b = design.scars[k];
        ScarInfo info;
        info.label = static_cast<std::int32_t>(scars.size() + 1);
        info.side = b.side;
        info.origin = design.mid.point(b.site).cast<float>();
        info.direction = Eigen::Vector3f(static_cast<float>(b.axis.x()), static_cast<float>(b.axis.y()), 0.0f);
        info.reach = static_cast<float>(b.reach);
        info.halfWidth = static_cast<float>(b.halfWidth);
        info.depth = static_cast<float>(b.depth);
        remap[k + 1] = info.label;
        scars.push_back(info);
    }
    for (std::int32_t& l : mesh.faceLabels) {
        if (l > 0) l = remap[static_cast<std::size_t>(l)];
    }
    return scars;
}

}  // namespace

double defaultToolLength(ToolType type, std::uint64_t seed) {
    const ToolTypeTraits& traits = toolTypeTraits(type);
    Rng rng(deriveSeed(seed, 0));
    return rng.uniform(traits.minLength, traits.maxLength);
}

StoneTool makeStoneTool(const ToolOptions& options) {
    const double length = options.length > 0.0 ? options.length : defaultToolLength(options.type, options.seed);
    if (!(length >= kMinToolLength && length <= kMaxToolLength)) {
        throw InvalidArgument("synthetic tool: length " + std::to_string(length) + " mm is outside [" +
                              std::to_string(kMinToolLength) + ", " + std::to_string(kMaxToolLength) + "] mm");
    }
    if (!(options.targetEdge >= 0.0) || (options.targetEdge > 0.0 && options.targetEdge < kFinestEdge)) {
        throw InvalidArgument("synthetic tool: target edge length must be 0 (automatic) or at least " +
                              std::to_string(kFinestEdge) + " mm");
    }
    const bool automatic = options.targetEdge == 0.0;
    const double edge = automatic ? std::min(kAutoEdge, length / 50.0) : options.targetEdge;
    const std::size_t cap = automatic ? std::max<std::size_t>(options.maxFaces, 1000) : kHardFaceLimit;

    const HeightfieldDesign design = designTool(options.type, options.seed, length);
    HeightfieldOptions meshing;
    meshing.targetEdge = edge;
    meshing.maxFaces = cap;
    meshing.coarsenToFit = automatic;
    HeightfieldMesh built = buildHeightfieldTool(design, meshing);

    StoneTool tool;
    tool.type = options.type;
    tool.seed = options.seed;
    tool.targetEdge = built.targetEdge;
    tool.mesh = std::move(built.mesh);
    tool.margin = std::move(built.margin);
    tool.scars = compactLabels(design, tool.mesh);
    const Aabb box = tool.mesh.vertices.bounds();
    tool.length = box.size().x();
    tool.width = box.size().y();
    tool.thickness = box.size().z();
    return tool;
}

std::pair<double, double> workingEdgeAngleRange(const StoneTool& tool) {
    double lo = 1e300, hi = -1e300;
    for (const EdgeAngleSample& s : tool.margin) {
        if (!s.workingEdge) continue;
        lo = std::min(lo, static_cast<double>(s.angleDeg));
        hi = std::max(hi, static_cast<double>(s.angleDeg));
    }
    if (lo > hi) return {0.0, 0.0};
    return {lo, hi};
}

}  // namespace lithoscan::synth
