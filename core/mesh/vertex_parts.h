// The parts of a set of faces joined through shared vertices: a union-find over the faces'
// corners, the one that orientation, the reconstruction's islands and hole filling's nesting
// test all need. root(v) names v's part by one of its vertices; a vertex on no face is a part
// of its own.
#pragma once

#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include "mesh/indexed_mesh.h"

namespace lithoscan {

class VertexParts {
public:
    VertexParts(std::size_t vertices, std::span<const Triangle> faces) : parent_(vertices) {
        std::iota(parent_.begin(), parent_.end(), 0u);
        for (const Triangle& t : faces) {
            parent_[root(t[0])] = root(t[1]);
            parent_[root(t[1])] = root(t[2]);
        }
    }
    // Halves the path it walks, so later questions are shorter.
    std::uint32_t root(std::uint32_t v) noexcept {
        while (parent_[v] != v) v = parent_[v] = parent_[parent_[v]];
        return v;
    }

private:
    std::vector<std::uint32_t> parent_;
};

}  // namespace lithoscan
