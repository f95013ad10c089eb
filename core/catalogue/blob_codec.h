// How the catalogue lays out the arrays it stores as blobs (internal to core/catalogue): face
// labels as little-endian int32, and merged point clouds in a small documented layout
// (docs/catalogue.md). Decoders check sizes and say what is wrong with a damaged blob.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <QByteArray>

#include "geometry/point_cloud.h"

namespace lithoscan::cat::blob {

QByteArray encodeLabels(const std::vector<std::int32_t>& labels);
// Throws CatalogueError naming `what` when the blob is not `faces` labels long.
std::vector<std::int32_t> decodeLabels(const QByteArray& bytes, std::size_t faces, const std::string& what);

// "LSPC", u32 layout version 1, u64 points, u32 channel flags (1 normals, 2 heads), then
// x[], y[], z[] as float32, normals nx[], ny[], nz[] when flagged, heads u8[] when flagged.
QByteArray encodeCloud(const PointCloud& cloud);
PointCloud decodeCloud(const QByteArray& bytes, const std::string& what);

}  // namespace lithoscan::cat::blob
