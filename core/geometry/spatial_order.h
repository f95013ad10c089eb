// Spatial ordering of points. Stages that visit every point and its neighbours run much faster
// when points close in space are close in memory; scanners and samplers deliver no such order.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/point_cloud.h"

namespace lithoscan {

// Point indices sorted along a Z-order (Morton) curve over the cloud's bounding box, 21 bits an
// axis. Deterministic: ties keep the input order.
std::vector<std::uint32_t> mortonOrder(const PointCloud& cloud);

}  // namespace lithoscan
