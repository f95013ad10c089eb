// Synthetic boards sampled per head (synthetic/head_sampler.h) with the artifact of every
// point known: the processing stages' tests hold their results against that.
#pragma once

#include <cstdint>
#include <vector>

#include <tbb/parallel_for.h>

#include "geometry/point_cloud.h"
#include "synthetic/board_scene.h"
#include "synthetic/head_sampler.h"

namespace lithoscan::test {

struct SampledBoard {
    synth::BoardScene scene;
    PointCloud points;                  // every head, board frame
    std::vector<std::int32_t> artifact; // per point: the scene artifact it was sampled from, -1 for added clutter
};

// Small deliberate head errors, as a calibration leaves them (a few micrometres).
inline synth::HeadSampleOptions residualHeadErrors(double spacing, std::uint64_t seed) {
    synth::HeadSampleOptions o;
    o.spacing = spacing;
    o.seed = seed;
    o.offset = {Eigen::Vector3d(0.004, -0.003, 0.002), Eigen::Vector3d(-0.003, 0.004, -0.002),
                Eigen::Vector3d(0.002, 0.003, 0.004), Eigen::Vector3d(-0.004, -0.002, -0.003)};
    o.rotation = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2e-5, 0, 0), Eigen::Vector3d(0, 2e-5, 0),
                  Eigen::Vector3d(0, 0, 2e-5)};
    return o;
}

inline SampledBoard sampleBoard(const synth::BoardOptions& bo, double spacing) {
    SampledBoard b;
    b.scene = synth::makeBoardScene(bo);
    std::vector<PointCloud> parts(b.scene.artifacts.size());
    tbb::parallel_for(std::size_t{0}, parts.size(), [&](std::size_t i) {
        const auto tool = synth::posedArtifact(b.scene, i);
        parts[i] = synth::sampleHeads(tool.mesh, residualHeadErrors(spacing, 100 + i));
    });
    b.points.enableHeads();
    for (std::size_t i = 0; i < parts.size(); ++i) {
        b.points.append(parts[i]);
        b.artifact.insert(b.artifact.end(), parts[i].size(), static_cast<std::int32_t>(i));
    }
    return b;
}

}  // namespace lithoscan::test
