// Little-endian writing and bounds-checked reading of payload fields (docs/protocol.md: every
// multi-byte field of the sensor-hub protocol is little-endian).
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace lithoscan::acq {

class ByteWriter {
public:
    explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}
    template <class T>
    ByteWriter& put(T v) {
        static_assert(std::is_arithmetic_v<T>);
        std::uint8_t b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        if constexpr (std::endian::native == std::endian::big)
            for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
        // resize + memcpy rather than insert: GCC 12 sees phantom overflows in vector's range
        // insert of a small array (-Wstringop-overflow, -Warray-bounds) once inlined.
        const std::size_t at = out_.size();
        out_.resize(at + sizeof(T));
        std::memcpy(out_.data() + at, b, sizeof(T));
        return *this;
    }
    // A fixed-size, NUL-padded text field (truncated to `size`).
    ByteWriter& putFixed(const std::string& s, std::size_t size) {
        for (std::size_t i = 0; i < size; ++i) out_.push_back(i < s.size() ? static_cast<std::uint8_t>(s[i]) : 0);
        return *this;
    }
    ByteWriter& putBytes(std::span<const std::uint8_t> b) {
        if (b.empty()) return *this;
        const std::size_t at = out_.size();
        out_.resize(at + b.size());
        std::memcpy(out_.data() + at, b.data(), b.size());
        return *this;
    }

private:
    std::vector<std::uint8_t>& out_;
};

// Reads fields in order; after a read past the end ok() is false and further reads return 0.
class ByteReader {
public:
    explicit ByteReader(std::span<const std::uint8_t> in) : in_(in) {}
    template <class T>
    T get() {
        static_assert(std::is_arithmetic_v<T>);
        T v{};
        if (!ok_ || in_.size() - pos_ < sizeof(T)) {
            ok_ = false;
            return v;
        }
        std::uint8_t b[sizeof(T)];
        std::memcpy(b, in_.data() + pos_, sizeof(T));
        if constexpr (std::endian::native == std::endian::big)
            for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
        std::memcpy(&v, b, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    std::string getFixed(std::size_t size) {
        if (!ok_ || in_.size() - pos_ < size) {
            ok_ = false;
            return {};
        }
        const char* p = reinterpret_cast<const char*>(in_.data() + pos_);
        std::size_t n = 0;
        while (n < size && p[n] != 0) ++n;
        pos_ += size;
        return std::string(p, n);
    }
    std::span<const std::uint8_t> rest() const { return in_.subspan(ok_ ? pos_ : in_.size()); }
    void skipAll() { pos_ = in_.size(); }
    bool ok() const noexcept { return ok_; }
    bool atEnd() const noexcept { return ok_ && pos_ == in_.size(); }
    std::size_t remaining() const noexcept { return ok_ ? in_.size() - pos_ : 0; }

private:
    std::span<const std::uint8_t> in_;
    std::size_t pos_ = 0;
    bool ok_ = true;
};

}  // namespace lithoscan::acq
