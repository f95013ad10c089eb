#include "reconstruction/vertex_fans.h"

#include <algorithm>

namespace lithoscan::recon {

VertexFans::VertexFans(std::size_t vertices) : slots_(vertices) {}

void VertexFans::push(std::size_t v, std::uint32_t f) {
    Slot& s = slots_[v];
    if (s.count & kSpilled) {
        spill_[s.face[0]].push_back(f);
    } else if (s.count < kInPlace) {
        s.face[s.count++] = f;
    } else {
        std::vector<std::uint32_t> list(s.face, s.face + s.count);
        list.push_back(f);
        s.face[0] = static_cast<std::uint32_t>(spill_.size());
        s.count = kSpilled;
        spill_.push_back(std::move(list));
    }
}

void VertexFans::erase(std::size_t v, std::uint32_t f) noexcept {
    const std::span<std::uint32_t> fan = mutableFan(v);
    const auto it = std::find(fan.begin(), fan.end(), f);
    if (it == fan.end()) return;
    std::copy(it + 1, fan.end(), it);
    truncate(v, fan.size() - 1);
}

void VertexFans::truncate(std::size_t v, std::size_t count) noexcept {
    Slot& s = slots_[v];
    if (s.count & kSpilled) spill_[s.face[0]].resize(std::min(count, spill_[s.face[0]].size()));
    else s.count = static_cast<std::uint32_t>(std::min<std::size_t>(count, s.count));
}

}  // namespace lithoscan::recon
