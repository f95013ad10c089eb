// Consistent Overhead Byte Stuffing (Cheshire and Baker, "Consistent Overhead Byte Stuffing",
// IEEE/ACM Transactions on Networking 7(2), 1999): re-encodes a packet so that it contains no
// zero byte, which then delimits frames on the serial line (docs/protocol.md section 2).
// Overhead: at most one byte per 254 bytes of input, plus one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace lithoscan::acq {

// Largest encoding of n bytes (without the 0x00 delimiter).
constexpr std::size_t cobsMaxEncodedSize(std::size_t n) noexcept { return n + n / 254 + 1; }

// Appends the encoding of `data` to `out` (no delimiter).
void cobsEncode(std::span<const std::uint8_t> data, std::vector<std::uint8_t>& out);
std::vector<std::uint8_t> cobsEncode(std::span<const std::uint8_t> data);

// Decodes one encoded frame (without its delimiter) into `out` (replacing its content).
// Returns false, leaving `out` unspecified, when the input is not a valid encoding: it contains
// a zero, or a code byte points past the end.
bool cobsDecode(std::span<const std::uint8_t> encoded, std::vector<std::uint8_t>& out);
std::optional<std::vector<std::uint8_t>> cobsDecode(std::span<const std::uint8_t> encoded);

}  // namespace lithoscan::acq
