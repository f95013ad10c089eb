#include "io/vertex_welder.h"

#include <bit>
#include <cstring>

namespace lithoscan::io {
namespace {

std::uint32_t keyBits(float v) noexcept {
    if (v == 0.f) v = 0.f;  // -0 and +0 are one position
    return std::bit_cast<std::uint32_t>(v);
}

std::uint64_t mix(std::uint32_t a, std::uint32_t b, std::uint32_t c) noexcept {
    // Multiply-xorshift over the three words (the finaliser of splitmix64).
    std::uint64_t h = (std::uint64_t{a} << 32 | b) * 0x9E3779B97F4A7C15ull ^ (std::uint64_t{c} * 0xC2B2AE3D27D4EB4Full);
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return h;
}

}  // namespace

VertexWelder::VertexWelder(std::size_t expectedCorners) {
    // Closed meshes have about one vertex per six corners; start there and grow if needed.
    std::size_t capacity = 1024;
    while (capacity < expectedCorners / 3) capacity *= 2;
    table_.assign(capacity, 0);
    const std::size_t vertices = expectedCorners / 5;
    x_.reserve(vertices);
    y_.reserve(vertices);
    z_.reserve(vertices);
    bits_.reserve(vertices * 3);
}

std::size_t VertexWelder::slotOf(std::uint32_t bx, std::uint32_t by, std::uint32_t bz) const noexcept {
    const std::size_t mask = table_.size() - 1;
    std::size_t s = static_cast<std::size_t>(mix(bx, by, bz)) & mask;
    for (;;) {
        const std::uint32_t entry = table_[s];
        if (entry == 0) return s;
        const std::uint32_t* k = &bits_[std::size_t{entry - 1} * 3];
        if (k[0] == bx && k[1] == by && k[2] == bz) return s;
        s = (s + 1) & mask;
    }
}

std::uint32_t VertexWelder::add(float x, float y, float z) {
    const std::uint32_t bx = keyBits(x), by = keyBits(y), bz = keyBits(z);
    std::size_t s = slotOf(bx, by, bz);
    if (table_[s] != 0) return table_[s] - 1;
    if ((x_.size() + 1) * 2 > table_.size()) {  // keep the load below one half
        grow();
        s = slotOf(bx, by, bz);
    }
    const auto index = static_cast<std::uint32_t>(x_.size());
    table_[s] = index + 1;
    x_.push_back(x);
    y_.push_back(y);
    z_.push_back(z);
    bits_.insert(bits_.end(), {bx, by, bz});
    return index;
}

void VertexWelder::grow() {
    std::vector<std::uint32_t> old(table_.size() * 2, 0);
    old.swap(table_);
    const std::size_t mask = table_.size() - 1;
    for (std::uint32_t entry : old) {
        if (entry == 0) continue;
        const std::uint32_t* k = &bits_[std::size_t{entry - 1} * 3];
        std::size_t s = static_cast<std::size_t>(mix(k[0], k[1], k[2])) & mask;
        while (table_[s] != 0) s = (s + 1) & mask;
        table_[s] = entry;
    }
}

PointCloud VertexWelder::takeVertices() {
    PointCloud cloud;
    cloud.xs() = std::move(x_);
    cloud.ys() = std::move(y_);
    cloud.zs() = std::move(z_);
    x_.clear(); y_.clear(); z_.clear();
    bits_.clear();
    table_.assign(1024, 0);
    return cloud;
}

}  // namespace lithoscan::io
