// What the end-to-end tests of lithoscan-cli share: running the command in a scratch folder,
// and small meshes whose right answer is obvious.
#pragma once

#include <string>

#include "mesh/indexed_mesh.h"
#include "e2e/run_command.h"
#include "test_support.h"

namespace lithoscan::test {

inline CommandResult cli(const std::string& args, const ScratchDir& dir) {
    return runCommand(LITHOSCAN_CLI, args, dir.path());
}

// A unit cube with its +x face (vertices 1, 3, 5, 7; two triangles) missing: one hole of four
// edges. Each remaining face pair carries its own label, 1 to 5.
inline IndexedMesh openCube() {
    IndexedMesh m;
    for (int i = 0; i < 8; ++i) m.vertices.addPoint({float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
    m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}};
    m.faceLabels = {1, 1, 2, 2, 3, 3, 4, 4, 5, 5};
    return m;
}

}  // namespace lithoscan::test
