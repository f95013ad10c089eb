// UninitializedAllocator: a std::allocator whose new elements are left uninitialised, for arrays
// that are written in parallel right after they are sized. Their fresh pages, which the kernel
// has to clear when they are first touched (slow on virtual machines: about 0.5 GB/s on this
// project's), are then touched by all threads at once instead of by one thread's zero-fill that
// the writes would overwrite anyway.
#pragma once

#include <memory>
#include <new>
#include <utility>

namespace lithoscan {

template <class T>
struct UninitializedAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = UninitializedAllocator<U>;
    };
    UninitializedAllocator() noexcept = default;
    template <class U>
    UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
    template <class U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

}  // namespace lithoscan
