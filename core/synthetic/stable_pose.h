// How a rigid object comes to rest on a flat surface (the glass board). An object lies on a
// facet of its convex hull, and stably so when the vertical through its centre of mass meets
// that facet inside it. Which stable facet a dropped object ends on follows the quasi-static
// rolling model of Wiegley, Rao and Goldberg ("Computing a statistical distribution of stable
// poses for a polyhedron", 1992; Moll and Erdmann, "Manipulation of pose distributions", 2002):
// a drop lands on a hull facet with probability proportional to the solid angle it subtends
// from the centre of mass, and an unstable facet tips over its edge nearest to the projected
// centre of mass onto the neighbouring facet, which lowers the centre of mass, until a stable
// facet is reached. The hull is Qhull's (Barber, Dobkin, Huhdanpaa, "The Quickhull algorithm
// for convex hulls", ACM TOMS 1996).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mesh/indexed_mesh.h"

namespace lithoscan::synth {

// Volume and centre of mass of the solid a closed, outward-oriented mesh bounds, uniform
// density (signed tetrahedra against the origin, i.e. the divergence theorem).
struct MassProperties {
    double volume = 0;  // mm^3; negative for an inward-oriented mesh
    Eigen::Vector3d centreOfMass = Eigen::Vector3d::Zero();
};
MassProperties massProperties(const IndexedMesh& mesh);

struct RestingPose {
    Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ();  // outward normal of the facet, object frame
    double offset = 0;       // the facet's plane is normal . x = offset
    double probability = 0;  // share of random drops that end on this facet
    double margin = 0;       // mm from the centre of mass' projection to the facet's boundary
    double height = 0;       // mm of the centre of mass above the facet
    std::vector<Eigen::Vector3d> support;  // corners of the facet polygon (object frame)
};

struct RestingPoseOptions {
    // A facet whose projected centre of mass is closer than this (mm) to its boundary counts as
    // unstable (it topples at the slightest touch). A smoothly curved object rests on tiny hull
    // facets, so when no facet is this stable the margin is dropped to 0: some facet always
    // holds the centre of mass above it (the one nearest to it).
    double minMargin = 0.0;
};

// The stable poses of the object a closed mesh bounds, most probable first (their
// probabilities sum to 1). Throws Error when the vertices span no volume or Qhull fails.
std::vector<RestingPose> restingPoses(const IndexedMesh& mesh, const RestingPoseOptions& options = {});

// The rotation that lays the object on `pose` (its facet's normal pointing down, -z) and then
// turns it by `yaw` radians about z. Applied to a vertex x, R x has z >= -pose.offset, with
// equality on the facet: add pose.offset to z to put the facet on z = 0.
Eigen::Matrix3d restingRotation(const RestingPose& pose, double yaw);

}  // namespace lithoscan::synth
