// Loads and stores of little- and big-endian scalars at unaligned addresses, for the binary
// formats (PLY, STL, PCD). memcpy compiles to a single move, __builtin_bswap to one bswap.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace lithoscan::io {

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big,
              "mixed-endian hosts are not supported");

template <class T>
inline T byteSwapped(T value) noexcept {
    static_assert(std::is_trivially_copyable_v<T>);
    if constexpr (sizeof(T) == 1) {
        return value;
    } else if constexpr (sizeof(T) == 2) {
        std::uint16_t u;
        std::memcpy(&u, &value, 2);
        u = __builtin_bswap16(u);
        std::memcpy(&value, &u, 2);
        return value;
    } else if constexpr (sizeof(T) == 4) {
        std::uint32_t u;
        std::memcpy(&u, &value, 4);
        u = __builtin_bswap32(u);
        std::memcpy(&value, &u, 4);
        return value;
    } else {
        static_assert(sizeof(T) == 8);
        std::uint64_t u;
        std::memcpy(&u, &value, 8);
        u = __builtin_bswap64(u);
        std::memcpy(&value, &u, 8);
        return value;
    }
}

// Reads a T stored at p in the file's byte order; `swap` is true when that differs from the host's.
template <class T>
inline T loadScalar(const char* p, bool swap) noexcept {
    T value;
    std::memcpy(&value, p, sizeof(T));
    return swap ? byteSwapped(value) : value;
}

template <class T>
inline void storeScalar(char* p, T value, bool swap) noexcept {
    if (swap) value = byteSwapped(value);
    std::memcpy(p, &value, sizeof(T));
}

// True when data in the given order must be swapped on this host.
inline bool needsSwap(bool fileIsLittleEndian) noexcept {
    return fileIsLittleEndian != (std::endian::native == std::endian::little);
}

}  // namespace lithoscan::io
