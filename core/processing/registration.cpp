#include "processing/registration.h"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "base/error.h"

namespace lithoscan::proc {

Eigen::Matrix4d ArtifactFrame::boardFromArtifact() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = rotation;
    m.topRightCorner<3, 1>() = origin;
    return m;
}

ArtifactFrame artifactFrame(const PointCloud& cloud) {
    if (cloud.size() < 3) throw InvalidArgument("an artifact frame needs at least three points");
    // Two passes in double, in point order: the same answer on any thread count.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < cloud.size(); ++i) c += cloud.position(i).cast<double>();
    c /= static_cast<double>(cloud.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3d d = cloud.position(i).cast<double>() - c;
        cov += d * d.transpose();
    }
    cov /= static_cast<double>(cloud.size());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);  // eigenvalues ascending
    Eigen::Vector3d ex = es.eigenvectors().col(2), ez = es.eigenvectors().col(0);
    if (ez.z() < 0) ez = -ez;
    constexpr double kAcross = 1e-6;
    if (ex.x() < -kAcross || (std::abs(ex.x()) <= kAcross && ex.y() < 0)) ex = -ex;
    const Eigen::Vector3d ey = ez.cross(ex);
    ArtifactFrame f;
    f.rotation.col(0) = ex;
    f.rotation.col(1) = ey;
    f.rotation.col(2) = ez;
    f.origin = c;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max()), hi = -lo;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3d a = f.toArtifact(cloud.position(i).cast<double>());
        lo = lo.cwiseMin(a);
        hi = hi.cwiseMax(a);
    }
    f.extent = hi - lo;
    return f;
}

void transformCloud(PointCloud& cloud, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
    const Eigen::Matrix3f Rf = R.cast<float>();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        cloud.setPosition(i, (R * cloud.position(i).cast<double>() + t).cast<float>());
        if (cloud.hasNormals()) cloud.setNormal(i, Rf * cloud.normal(i));
    }
}

void toArtifactFrame(PointCloud& cloud, const ArtifactFrame& f) {
    transformCloud(cloud, f.rotation.transpose(), -(f.rotation.transpose() * f.origin));
}

void toBoardFrame(PointCloud& cloud, const ArtifactFrame& f) { transformCloud(cloud, f.rotation, f.origin); }

}  // namespace lithoscan::proc
