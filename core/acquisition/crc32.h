// CRC-32 as in IEEE 802.3, zlib and PNG (reflected polynomial 0xEDB88320, initial value and
// final xor 0xFFFFFFFF; check value of "123456789" is 0xCBF43926). Slicing-by-8 tables, so the
// frame decoder is far from being limited by it (docs/protocol.md section 3).
#pragma once

#include <cstdint>
#include <span>

namespace lithoscan::acq {

std::uint32_t crc32(std::span<const std::uint8_t> data) noexcept;
// Continues a running CRC: crc32Update(crc32Update(0, a), b) == crc32(a then b).
std::uint32_t crc32Update(std::uint32_t crc, std::span<const std::uint8_t> data) noexcept;

}  // namespace lithoscan::acq
