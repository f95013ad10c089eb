// What a PLY file carries beside the mesh that readMesh returns (mesh_io.h): its header's
// comment lines and its per-face colours. PLY (Greg Turk, "The PLY Polygon File Format", 1994)
// allows "comment" lines anywhere in the header, and any element may carry more properties
// than a reader knows; Lithoscan's exporters put the catalogue's metadata and legend in
// comments and the colour of each face's label in the face element's red, green and blue.
// Separate from readMesh so that the mesh type stays what every other format fills.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "geometry/point_cloud.h"

namespace lithoscan::io {

// The text of every "comment" line of the header, in order, without the keyword and the one
// blank that follows it ("obj_info" lines are not comments and are left out). IoError as
// readMesh for a file that is not PLY.
std::vector<std::string> readPlyComments(const std::filesystem::path& path);

// One colour per triangle, in the order of readMesh's triangles (a polygon fanned into n - 2
// triangles gives its colour n - 2 times); empty when the face element has no scalar red,
// green and blue. Integer colours are taken as they are (clamped to 0-255), float ones as
// fractions of one. IoError for a file readMesh would refuse.
std::vector<Rgb> readPlyFaceColors(const std::filesystem::path& path);

}  // namespace lithoscan::io
