// Half-edge keys (a -> b) to faces for small face sets: open addressing with linear probing, so
// a patch of a few hundred faces costs no allocation per entry, as a node-based map would.
// Erased entries become tombstones. Used by loop triangulation (the fit of each patch) and by
// hole filling's point insertion (the faces across an edge, for splits and flips).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lithoscan {

inline std::uint64_t halfEdgeKey(std::uint32_t a, std::uint32_t b) { return (static_cast<std::uint64_t>(a) << 32) | b; }

class HalfEdgeTable {
public:
    explicit HalfEdgeTable(std::size_t expected) {
        std::size_t cap = 64;
        while (cap < 2 * expected) cap *= 2;
        key_.assign(cap, kEmpty);
        value_.resize(cap);
    }
    // Keeps the first value given for a key.
    void insert(std::uint64_t k, std::uint32_t v) {
        if (contains(k)) return;  // (it may lie past a tombstone, where the probe below stops)
        if (2 * (used_ + 1) > key_.size()) grow();
        std::size_t s = slot(k);
        while (key_[s] != kEmpty && key_[s] != kDead) s = (s + 1) & (key_.size() - 1);
        if (key_[s] == kEmpty) ++used_;
        key_[s] = k;
        value_[s] = v;
    }
    // Sets the value, inserting the key when it is new.
    void assign(std::uint64_t k, std::uint32_t v) {
        if (std::uint32_t* at = findMutable(k)) {
            *at = v;
            return;
        }
        insert(k, v);
    }
    const std::uint32_t* find(std::uint64_t k) const {
        for (std::size_t s = slot(k);; s = (s + 1) & (key_.size() - 1)) {
            if (key_[s] == kEmpty) return nullptr;
            if (key_[s] == k) return &value_[s];
        }
    }
    bool contains(std::uint64_t k) const { return find(k) != nullptr; }
    void erase(std::uint64_t k) {
        for (std::size_t s = slot(k);; s = (s + 1) & (key_.size() - 1)) {
            if (key_[s] == kEmpty) return;
            if (key_[s] == k) {
                key_[s] = kDead;
                return;
            }
        }
    }

private:
    static constexpr std::uint64_t kEmpty = ~std::uint64_t{0}, kDead = ~std::uint64_t{0} - 1;
    std::size_t slot(std::uint64_t k) const {
        return static_cast<std::size_t>((k * 0x9e3779b97f4a7c15ull) >> 32) & (key_.size() - 1);
    }
    std::uint32_t* findMutable(std::uint64_t k) {
        for (std::size_t s = slot(k);; s = (s + 1) & (key_.size() - 1)) {
            if (key_[s] == kEmpty) return nullptr;
            if (key_[s] == k) return &value_[s];
        }
    }
    void grow() {
        std::vector<std::uint64_t> keys(2 * key_.size(), kEmpty);
        std::vector<std::uint32_t> values(keys.size());
        keys.swap(key_);
        values.swap(value_);
        used_ = 0;
        for (std::size_t i = 0; i < keys.size(); ++i)
            if (keys[i] != kEmpty && keys[i] != kDead) insert(keys[i], values[i]);
    }
    std::vector<std::uint64_t> key_;
    std::vector<std::uint32_t> value_;
    std::size_t used_ = 0;  // slots not empty (tombstones included)
};

}  // namespace lithoscan
