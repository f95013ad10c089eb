// Registration of one artifact's points to its own coordinate system (seed paper section III:
// "the obtained point clouds are aligned in a coordinate system of each object"; the glass
// board's frame is the common reference because the board does not move during the scan).
//
// The artifact frame (docs/processing.md):
//   origin  the centroid of the artifact's points;
//   axes    the principal axes of their covariance: x the longest (the artifact's length),
//           z the shortest (its thickness), y = z x x (right-handed);
//   signs   z points away from the glass (positive board z component); x has a positive
//           board x component (or, when x lies across the board's x, a positive board y
//           component); y follows from the right hand.
// board = rotation * artifact + origin, so the board transform is kept and nothing is lost.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/point_cloud.h"
#include "mesh/indexed_mesh.h"

namespace lithoscan::proc {

struct ArtifactFrame {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // columns: the artifact's axes in board coordinates
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();        // board coordinates, mm
    Eigen::Vector3d extent = Eigen::Vector3d::Zero();        // mm: size of the points' box along the artifact's axes

    Eigen::Vector3d toBoard(const Eigen::Vector3d& a) const { return rotation * a + origin; }
    Eigen::Vector3d toArtifact(const Eigen::Vector3d& b) const { return rotation.transpose() * (b - origin); }
    Eigen::Matrix4d boardFromArtifact() const;
};

// The frame of a cloud in board coordinates. Throws InvalidArgument for fewer than 3 points.
ArtifactFrame artifactFrame(const PointCloud& boardPoints);

// p' = R p + t for positions, R n for normals.
void transformCloud(PointCloud& cloud, const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
void toArtifactFrame(PointCloud& cloud, const ArtifactFrame& frame);
void toBoardFrame(PointCloud& cloud, const ArtifactFrame& frame);

}  // namespace lithoscan::proc
