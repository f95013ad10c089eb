// The line and token scanner shared by the text formats (XYZ, ascii PLY, OFF, OBJ, ascii STL,
// ascii PCD). It walks a buffer line by line, counts lines so that every error names one, and
// parses numbers with std::from_chars (exact, locale-independent, and fast in GCC 12, which
// implements it with the Eisel-Lemire algorithm).
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

#include "base/error.h"

namespace lithoscan::io {

inline bool isBlank(char c) noexcept {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Lines of a buffer. A line ends at '\n'; a '\r' before it (Windows files) is dropped.
class TextScanner {
public:
    // Scans text from byte `start`, whose line is `firstLine` (for a body after a header).
    TextScanner(std::string_view text, const std::filesystem::path& file, std::size_t start = 0,
                std::uint64_t firstLine = 1) noexcept
        : text_(text), file_(file), pos_(start), next_(firstLine) {}

    // The next line without its terminator; false at the end of the text.
    bool nextLine(std::string_view& line) noexcept {
        if (pos_ >= text_.size()) return false;
        const char* begin = text_.data() + pos_;
        const std::size_t left = text_.size() - pos_;
        const void* nl = std::memchr(begin, '\n', left);
        std::size_t len = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : left;
        pos_ += nl ? len + 1 : len;
        if (len > 0 && begin[len - 1] == '\r') --len;
        line = {begin, len};
        line_ = next_++;
        return true;
    }

    std::uint64_t lineNumber() const noexcept { return line_; }  // of the line last returned
    std::size_t offset() const noexcept { return pos_; }         // byte after that line
    std::size_t remainingBytes() const noexcept { return text_.size() - pos_; }
    const std::filesystem::path& file() const noexcept { return file_; }

    [[noreturn]] void fail(const std::string& message) const { failAt(line_, message); }
    [[noreturn]] void failAt(std::uint64_t line, const std::string& message) const {
        throw IoError(file_, FileLocation::atLine(line), message);
    }

private:
    std::string_view text_;
    const std::filesystem::path& file_;
    std::size_t pos_;
    std::uint64_t line_ = 0;
    std::uint64_t next_;
};

// Whitespace-separated tokens of one line.
class Tokenizer {
public:
    explicit Tokenizer(std::string_view line) noexcept : p_(line.data()), end_(line.data() + line.size()) {}

    bool next(std::string_view& token) noexcept {
        while (p_ < end_ && isBlank(*p_)) ++p_;
        if (p_ == end_) return false;
        const char* start = p_;
        while (p_ < end_ && !isBlank(*p_)) ++p_;
        token = {start, static_cast<std::size_t>(p_ - start)};
        return true;
    }
    // True when only blanks are left.
    bool atEnd() noexcept {
        while (p_ < end_ && isBlank(*p_)) ++p_;
        return p_ == end_;
    }
    std::string_view rest() noexcept {
        atEnd();
        return {p_, static_cast<std::size_t>(end_ - p_)};
    }

private:
    const char* p_;
    const char* end_;
};

// Numbers: the whole token must be the number; a leading '+' is accepted (from_chars alone
// refuses it). A float that underflows reads as zero; one that overflows is refused.
template <class Float>
inline bool parseFloat(std::string_view token, Float& out) noexcept {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first != last && *first == '+') {
        ++first;
        if (first != last && *first == '-') return false;
    }
    const auto [ptr, ec] = std::from_chars(first, last, out);
    if (ptr != last || first == last) return false;
    if (ec == std::errc::result_out_of_range) {
        // Underflow (a magnitude below the smallest subnormal) reads as a signed zero.
        const std::string_view digits(first, static_cast<std::size_t>(last - first));
        const std::size_t e = digits.find_first_of("eE");
        if (e == std::string_view::npos || e + 1 >= digits.size() || digits[e + 1] != '-') return false;
        out = digits.front() == '-' ? -Float(0) : Float(0);
        return true;
    }
    return ec == std::errc();
}

inline bool parseInteger(std::string_view token, std::int64_t& out) noexcept {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first != last && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, out);
    return ec == std::errc() && ptr == last && first != last;
}

// A token for a message: quoted, cut to 40 characters, control bytes shown as \xNN.
inline std::string quoteToken(std::string_view token) {
    std::string s = "'";
    const std::size_t n = token.size() < 40 ? token.size() : 40;
    for (std::size_t i = 0; i < n; ++i) {
        const auto c = static_cast<unsigned char>(token[i]);
        if (c < 0x20 || c >= 0x7f) {
            static constexpr char hex[] = "0123456789abcdef";
            s += "\\x";
            s += hex[c >> 4];
            s += hex[c & 15];
        } else {
            s += static_cast<char>(c);
        }
    }
    if (token.size() > n) s += "...";
    return s + "'";
}

}  // namespace lithoscan::io
