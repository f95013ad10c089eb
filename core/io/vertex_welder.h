// Merging bit-identical vertices into one indexed vertex, for formats that store every
// triangle corner separately (STL). An open-addressing hash table over the position bits keeps
// this linear in the corner count; -0 and +0 count as the same coordinate. Vertices keep the
// order of their first appearance, so the result does not depend on the table.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/point_cloud.h"

namespace lithoscan::io {

class VertexWelder {
public:
    explicit VertexWelder(std::size_t expectedCorners = 0);

    // The index of the vertex at (x, y, z), added if new.
    std::uint32_t add(float x, float y, float z);
    std::size_t size() const noexcept { return x_.size(); }

    // The merged vertices; the welder is empty afterwards.
    PointCloud takeVertices();

private:
    void grow();
    std::size_t slotOf(std::uint32_t bx, std::uint32_t by, std::uint32_t bz) const noexcept;

    std::vector<std::uint32_t> table_;  // vertex index + 1; 0 marks a free slot
    std::vector<float> x_, y_, z_;
    std::vector<std::uint32_t> bits_;  // 3 per vertex, the keys
};

}  // namespace lithoscan::io
