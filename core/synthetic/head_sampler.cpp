#include "synthetic/head_sampler.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "synthetic/scan_sampler.h"

namespace lithoscan::synth {

PointCloud sampleHeads(const IndexedMesh& mesh, const HeadSampleOptions& o) {
    PointCloud out;
    out.enableHeads();
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) centroid += mesh.vertices.position(i).cast<double>();
    if (!mesh.vertices.empty()) centroid /= static_cast<double>(mesh.vertices.size());
    const float minCos = static_cast<float>(std::cos(o.maxViewAngle * std::numbers::pi / 180.0));
    for (int h = 0; h < kHeadCount; ++h) {
        if (!(o.headMask & (1u << h))) continue;
        const Head head = headFromIndex(h);
        const Eigen::Vector3f view = headViewDirection(head);
        IndexedMesh seen;
        seen.vertices = mesh.vertices.clone();
        for (const auto& t : mesh.triangles) {
            const Eigen::Vector3f a = mesh.vertices.position(t[0]), b = mesh.vertices.position(t[1]),
                                  c = mesh.vertices.position(t[2]);
            const Eigen::Vector3f n = (b - a).cross(c - a);
            const float len = n.norm();
            if (len > 0 && n.dot(view) > minCos * len) seen.triangles.push_back(t);
        }
        if (seen.triangles.empty()) continue;
        SampleOptions so;
        so.spacing = o.spacing;
        so.noise = o.noise;
        so.seed = o.seed * 7919 + static_cast<std::uint64_t>(h) + 1;
        SampledCloud s = sampleScan(seen, so);
        const double angle = o.rotation[static_cast<std::size_t>(h)].norm();
        const Eigen::Matrix3d R = angle > 0 ? Eigen::AngleAxisd(angle, o.rotation[static_cast<std::size_t>(h)] / angle).toRotationMatrix()
                                            : Eigen::Matrix3d::Identity();
        const Eigen::Vector3d t = o.offset[static_cast<std::size_t>(h)];
        const std::size_t base = out.size();
        out.resize(base + s.cloud.size());
        for (std::size_t i = 0; i < s.cloud.size(); ++i) {
            const Eigen::Vector3d p = R * (s.cloud.position(i).cast<double>() - centroid) + centroid + t;
            out.setPosition(base + i, p.cast<float>());
            out.setHead(base + i, head);
        }
    }
    return out;
}

}  // namespace lithoscan::synth
