#include "bench_support_table.h"

#include <algorithm>
#include <cstdarg>
#include <utility>

namespace lithoscan::bench {

Table::Table(std::string title, std::vector<Column> columns) : title_(std::move(title)), columns_(std::move(columns)) {}

void Table::addRow(std::vector<std::string> cells) {
    cells.resize(columns_.size());
    rows_.push_back(std::move(cells));
}

void Table::addNote(std::string note) { notes_.push_back(std::move(note)); }

void Table::print(std::FILE* out, bool markdown) const {
    std::vector<std::size_t> width(columns_.size());
    for (std::size_t c = 0; c < columns_.size(); ++c) {
        width[c] = columns_[c].header.size();
        for (const auto& row : rows_) width[c] = std::max(width[c], row[c].size());
    }
    auto cell = [&](const std::string& text, std::size_t c) {
        const std::string pad(width[c] - text.size(), ' ');
        return columns_[c].leftAligned ? text + pad : pad + text;
    };
    auto line = [&](auto&& textOf) {
        std::string s = markdown ? "|" : "";
        for (std::size_t c = 0; c < columns_.size(); ++c) {
            s.append(markdown || c ? " " : "").append(!markdown && c ? " " : "");
            s.append(cell(textOf(c), c)).append(markdown ? " |" : "");
        }
        if (!markdown) s.erase(s.find_last_not_of(' ') + 1);  // a left-aligned last column pads nothing
        std::fprintf(out, "%s\n", s.c_str());
    };

    std::fprintf(out, markdown ? "**%s**\n\n" : "%s\n", title_.c_str());
    line([&](std::size_t c) { return columns_[c].header; });
    if (markdown) {
        std::string s = "|";
        for (std::size_t c = 0; c < columns_.size(); ++c) {
            const std::string dashes(std::max<std::size_t>(width[c], 3) - 1, '-');
            s.append(columns_[c].leftAligned ? " :" : " ").append(dashes).append(columns_[c].leftAligned ? " |" : ": |");
        }
        std::fprintf(out, "%s\n", s.c_str());
    } else {
        std::size_t total = 0;
        for (std::size_t w : width) total += w;
        std::fprintf(out, "%s\n", std::string(total + 2 * (columns_.size() - 1), '-').c_str());
    }
    for (const auto& row : rows_) line([&](std::size_t c) { return row[c]; });
    if (!notes_.empty()) std::fprintf(out, "\n");
    for (const auto& n : notes_) std::fprintf(out, markdown ? "- %s\n" : "  %s\n", n.c_str());
    std::fprintf(out, "\n");
}

std::string withThousands(unsigned long long n) {
    std::string digits = std::to_string(n), s;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i && (digits.size() - i) % 3 == 0) s += ',';
        s += digits[i];
    }
    return s;
}

std::string format(const char* fmt, ...) {
    char buffer[512];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(buffer, sizeof buffer, fmt, args);
    va_end(args);
    return buffer;
}

std::string seconds(double s) {
    if (s < 0.1) return format("%.4f", s);
    if (s < 1) return format("%.3f", s);
    if (s < 10) return format("%.2f", s);
    if (s < 100) return format("%.1f", s);
    return format("%.0f", s);
}

}  // namespace lithoscan::bench
