// The faces around each vertex, as TriangleAssembly keeps them while it builds the surface
// (seed paper section II, step 6: every test of a new triangle looks at its corners' fans).
// A vertex of a Delaunay surface has about six faces: up to seven sit in place in one block of
// memory for all vertices, and only a vertex with more gets a list of its own. A small vector
// per vertex cost a million allocations and about 72 MB for a million points, all of it fresh
// memory that the kernel must clear; this costs 32 MB, and a fan is half a cache line.
// Fans keep the order their faces came in, as a vector would.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace lithoscan::recon {

class VertexFans {
public:
    explicit VertexFans(std::size_t vertices);

    std::size_t size() const noexcept { return slots_.size(); }
    std::span<const std::uint32_t> operator[](std::size_t v) const noexcept {
        const Slot& s = slots_[v];
        if (s.count & kSpilled) return spill_[s.face[0]];
        return {s.face, s.count};
    }
    bool empty(std::size_t v) const noexcept { return (*this)[v].empty(); }

    // Appends face f to v's fan.
    void push(std::size_t v, std::uint32_t f);
    // Removes the last face of v's fan; the first occurrence of f; all but the first `count`.
    void pop(std::size_t v) noexcept { truncate(v, (*this)[v].size() - 1); }
    void erase(std::size_t v, std::uint32_t f) noexcept;
    void truncate(std::size_t v, std::size_t count) noexcept;
    // v's fan to rewrite in place (with truncate: renaming and dropping faces). Distinct
    // vertices may be rewritten from different threads.
    std::span<std::uint32_t> mutableFan(std::size_t v) noexcept {
        Slot& s = slots_[v];
        if (s.count & kSpilled) return spill_[s.face[0]];
        return {s.face, s.count};
    }

private:
    static constexpr std::uint32_t kInPlace = 7;
    static constexpr std::uint32_t kSpilled = 0x80000000u;  // in count: the fan is in spill_[face[0]]
    struct Slot {
        std::uint32_t count = 0;
        std::uint32_t face[kInPlace];
    };
    std::vector<Slot> slots_;
    std::vector<std::vector<std::uint32_t>> spill_;
};

}  // namespace lithoscan::recon
