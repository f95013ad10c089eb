#include "acquisition/cobs.h"

#include <cstring>

namespace lithoscan::acq {

void cobsEncode(std::span<const std::uint8_t> data, std::vector<std::uint8_t>& out) {
    const std::size_t start = out.size();
    out.resize(start + cobsMaxEncodedSize(data.size()));
    std::uint8_t* dst = out.data() + start;
    std::uint8_t* code = dst++;  // where the current block's code byte goes
    std::uint8_t run = 1;        // code value: 1 + bytes in the block so far
    for (std::uint8_t byte : data) {
        if (byte == 0) {
            *code = run;
            code = dst++;
            run = 1;
            continue;
        }
        *dst++ = byte;
        if (++run == 0xFF) {  // a full block of 254 non-zero bytes: no implied zero after it
            *code = run;
            code = dst++;
            run = 1;
        }
    }
    *code = run;
    out.resize(static_cast<std::size_t>(dst - out.data()));
}

std::vector<std::uint8_t> cobsEncode(std::span<const std::uint8_t> data) {
    std::vector<std::uint8_t> out;
    cobsEncode(data, out);
    return out;
}

bool cobsDecode(std::span<const std::uint8_t> encoded, std::vector<std::uint8_t>& out) {
    out.resize(encoded.size());  // decoding never grows
    std::uint8_t* dst = out.data();
    const std::uint8_t* p = encoded.data();
    const std::uint8_t* end = p + encoded.size();
    while (p < end) {
        const std::uint8_t code = *p++;
        if (code == 0) return false;
        const std::size_t n = code - 1u;
        if (n > static_cast<std::size_t>(end - p)) return false;
        if (std::memchr(p, 0, n) != nullptr) return false;
        std::memcpy(dst, p, n);
        dst += n;
        p += n;
        // A zero follows every block but a full one (0xFF) and the last one.
        if (code != 0xFF && p < end) *dst++ = 0;
    }
    out.resize(static_cast<std::size_t>(dst - out.data()));
    return true;
}

std::optional<std::vector<std::uint8_t>> cobsDecode(std::span<const std::uint8_t> encoded) {
    std::vector<std::uint8_t> out;
    if (!cobsDecode(encoded, out)) return std::nullopt;
    return out;
}

}  // namespace lithoscan::acq
