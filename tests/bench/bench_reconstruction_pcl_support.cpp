#include "bench_reconstruction_pcl_support.h"

#include <numbers>
#include <stdexcept>

#include <pcl/PolygonMesh.h>
#include <pcl/common/io.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/pcl_config.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/gp3.h>

namespace lithoscan::bench {

struct PclGreedyProjection::Impl {
    pcl::PointCloud<pcl::PointXYZ>::Ptr points{new pcl::PointCloud<pcl::PointXYZ>};
    pcl::PolygonMesh mesh;
};

PclGreedyProjection::PclGreedyProjection(const PointCloud& cloud) : impl_(std::make_unique<Impl>()) {
    auto& pts = *impl_->points;
    pts.resize(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) pts[i] = pcl::PointXYZ(cloud.xs()[i], cloud.ys()[i], cloud.zs()[i]);
    pts.width = static_cast<std::uint32_t>(cloud.size());
    pts.height = 1;
}

PclGreedyProjection::~PclGreedyProjection() = default;

void PclGreedyProjection::reconstruct(const GreedyProjectionOptions& o, double meanSpacing) {
    constexpr double kDeg = std::numbers::pi / 180.0;

    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimation;  // 0 threads: one per core
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    estimation.setInputCloud(impl_->points);
    estimation.setSearchMethod(tree);
    estimation.setKSearch(o.normalK);
    pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
    estimation.compute(*normals);

    pcl::PointCloud<pcl::PointNormal>::Ptr withNormals(new pcl::PointCloud<pcl::PointNormal>);
    pcl::concatenateFields(*impl_->points, *normals, *withNormals);
    normals.reset();  // GP3 reads the concatenated copy only

    pcl::search::KdTree<pcl::PointNormal>::Ptr tree2(new pcl::search::KdTree<pcl::PointNormal>);
    tree2->setInputCloud(withNormals);
    pcl::GreedyProjectionTriangulation<pcl::PointNormal> gp3;
    gp3.setSearchRadius(o.radiusOverSpacing * meanSpacing);
    gp3.setMu(o.mu);
    gp3.setMaximumNearestNeighbors(o.maxNeighbours);
    gp3.setMaximumSurfaceAngle(o.maxSurfaceAngleDeg * kDeg);
    gp3.setMinimumAngle(o.minAngleDeg * kDeg);
    gp3.setMaximumAngle(o.maxAngleDeg * kDeg);
    gp3.setNormalConsistency(o.normalConsistency);
    gp3.setInputCloud(withNormals);
    gp3.setSearchMethod(tree2);
    gp3.reconstruct(impl_->mesh);
}

IndexedMesh PclGreedyProjection::mesh() const {
    IndexedMesh m;
    const auto& pts = *impl_->points;
    m.vertices.resize(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) m.vertices.setPosition(i, pts[i].getVector3fMap());
    m.triangles.reserve(impl_->mesh.polygons.size());
    for (const pcl::Vertices& p : impl_->mesh.polygons) {
        if (p.vertices.size() != 3) throw std::runtime_error("GP3 returned a polygon that is not a triangle");
        auto index = [](pcl::index_t i) { return static_cast<std::uint32_t>(i); };  // GP3 gives indices >= 0
        m.triangles.push_back({index(p.vertices[0]), index(p.vertices[1]), index(p.vertices[2])});
    }
    return m;
}

const char* pclVersion() noexcept { return PCL_VERSION_PRETTY; }

}  // namespace lithoscan::bench
