// Formatting numbers into an AtomicFileWriter's buffer for the text formats. std::to_chars gives
// the shortest text for a requested number of significant digits without locale effects, so a
// file written on a German desktop still has decimal points; 9 significant digits reproduce
// every float exactly (IEEE 754-2008 section 5.12.2).
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

#include "base/error.h"
#include "io/atomic_file.h"

namespace lithoscan::io {

class TextOut {
public:
    // precision: significant digits of floats, 1 to 17.
    TextOut(AtomicFileWriter& file, int precision) : file_(file), precision_(precision) {
        if (precision < 1 || precision > 17) {
            throw InvalidArgument("text precision must be 1 to 17 significant digits, got " +
                                  std::to_string(precision));
        }
    }

    TextOut& number(float value) {
        char* p = file_.reserve(kMaxNumber);
        const auto r = std::to_chars(p, p + kMaxNumber, value, std::chars_format::general, precision_);
        file_.advance(static_cast<std::size_t>(r.ptr - p));
        return *this;
    }
    TextOut& integer(std::int64_t value) {
        char* p = file_.reserve(kMaxNumber);
        const auto r = std::to_chars(p, p + kMaxNumber, value);
        file_.advance(static_cast<std::size_t>(r.ptr - p));
        return *this;
    }
    TextOut& put(char c) {
        *file_.reserve(1) = c;
        file_.advance(1);
        return *this;
    }
    TextOut& put(std::string_view text) {
        file_.write(text);
        return *this;
    }

private:
    static constexpr std::size_t kMaxNumber = 48;
    AtomicFileWriter& file_;
    int precision_;
};

}  // namespace lithoscan::io
