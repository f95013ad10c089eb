// Holes cut where a scan leaves them, in meshes whose right answer is known: a synthetic tool is
// scanned and reconstructed, then faces in a region are removed (under the tool, in a scar's
// concavity, next to the sharp margin, a long thin strip, a non-convex region, many small
// ones). The ground truth is the tool's own closed mesh.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mesh/indexed_mesh.h"
#include "reconstruction/reconstruction.h"
#include "synthetic/scan_sampler.h"
#include "synthetic/stone_tool.h"

namespace lithoscan::test {

constexpr double kScanSpacing = 0.2;

struct ScannedTool {
    synth::StoneTool truth;
    IndexedMesh mesh;  // reconstructed from a scan at kScanSpacing, closed
};

inline ScannedTool scannedTool(synth::ToolType type, double length, std::uint64_t seed = 1) {
    ScannedTool s;
    synth::ToolOptions tool;
    tool.type = type;
    tool.seed = seed;
    tool.length = length;
    s.truth = synth::makeStoneTool(tool);
    synth::SampleOptions sample;
    sample.spacing = kScanSpacing;
    sample.noise = 0.02;
    sample.seed = seed;
    s.mesh = recon::reconstruct(synth::sampleScan(s.truth.mesh, sample).cloud);
    return s;
}

inline Eigen::Vector3f centroid(const IndexedMesh& m, std::size_t f) {
    const Triangle& t = m.triangles[f];
    return (m.vertices.position(t[0]) + m.vertices.position(t[1]) + m.vertices.position(t[2])) / 3.f;
}
inline Eigen::Vector3f normalOf(const IndexedMesh& m, std::size_t f) {
    const Triangle& t = m.triangles[f];
    const Eigen::Vector3f a = m.vertices.position(t[0]);
    return (m.vertices.position(t[1]) - a).cross(m.vertices.position(t[2]) - a).normalized();
}

// Removes the faces for which cut(mesh, face) holds and the vertices no face uses any more.
inline std::size_t cutFaces(IndexedMesh& mesh, const std::function<bool(const IndexedMesh&, std::size_t)>& cut) {
    std::vector<Triangle> kept;
    std::vector<std::int32_t> labels;
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        if (cut(mesh, f)) continue;
        kept.push_back(mesh.triangles[f]);
        if (mesh.hasFaceLabels()) labels.push_back(mesh.faceLabels[f]);
    }
    const std::size_t removed = mesh.triangles.size() - kept.size();
    std::vector<std::uint32_t> remap(mesh.vertices.size(), UINT32_MAX), order;
    for (auto& t : kept)
        for (auto& v : t) {
            if (remap[v] == UINT32_MAX) {
                remap[v] = static_cast<std::uint32_t>(order.size());
                order.push_back(v);
            }
            v = remap[v];
        }
    mesh.vertices = mesh.vertices.select(order);
    mesh.triangles = std::move(kept);
    mesh.faceLabels = std::move(labels);
    return removed;
}

// The mesh vertex nearest to p.
inline Eigen::Vector3f nearestVertex(const IndexedMesh& m, const Eigen::Vector3f& p) {
    Eigen::Vector3f best = m.vertices.position(0);
    for (std::size_t i = 1; i < m.vertices.size(); ++i)
        if ((m.vertices.position(i) - p).squaredNorm() < (best - p).squaredNorm()) best = m.vertices.position(i);
    return best;
}

// A ball of radius r about the surface point nearest to p, on the faces whose normal turns
// less than maxDegrees from `side` (all faces when side is zero).
inline std::function<bool(const IndexedMesh&, std::size_t)> ball(const Eigen::Vector3f& c, float r,
                                                                  Eigen::Vector3f side = Eigen::Vector3f::Zero(),
                                                                  float maxDegrees = 90.f) {
    return [=](const IndexedMesh& m, std::size_t f) {
        if ((centroid(m, f) - c).norm() > r) return false;
        if (side.squaredNorm() == 0) return true;
        return normalOf(m, f).dot(side.normalized()) > std::cos(maxDegrees * 3.14159265f / 180.f);
    };
}

// The patch alone (the faces labelled kLabelFilled), for its distance to the ground truth.
inline IndexedMesh filledPart(const IndexedMesh& m) {
    IndexedMesh p;
    std::vector<std::uint32_t> remap(m.vertices.size(), UINT32_MAX), order;
    for (std::size_t f = 0; f < m.triangles.size(); ++f) {
        if (m.faceLabels[f] != kLabelFilled) continue;
        Triangle t = m.triangles[f];
        for (auto& v : t) {
            if (remap[v] == UINT32_MAX) {
                remap[v] = static_cast<std::uint32_t>(order.size());
                order.push_back(v);
            }
            v = remap[v];
        }
        p.triangles.push_back(t);
    }
    p.vertices = m.vertices.select(order);
    return p;
}

inline std::vector<std::uint32_t> filledFaces(const IndexedMesh& m) {
    std::vector<std::uint32_t> f;
    for (std::uint32_t i = 0; i < m.triangles.size(); ++i)
        if (m.faceLabels[i] == kLabelFilled) f.push_back(i);
    return f;
}

}  // namespace lithoscan::test
