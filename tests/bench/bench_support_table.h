// A table of figures printed either aligned for a terminal or as a GitHub markdown table that
// can be pasted into docs/, with the same content; plus the number formats the benchmarks share.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace lithoscan::bench {

class Table {
public:
    struct Column {
        std::string header;
        bool leftAligned = false;  // text columns; figures are right-aligned
    };

    Table(std::string title, std::vector<Column> columns);

    // A row with one cell per column (missing cells are left blank).
    void addRow(std::vector<std::string> cells);
    // A line printed under the table (a footnote that says how to read a figure).
    void addNote(std::string note);

    void print(std::FILE* out, bool markdown) const;

private:
    std::string title_;
    std::vector<Column> columns_;
    std::vector<std::vector<std::string>> rows_;
    std::vector<std::string> notes_;
};

// 1234567 -> "1,234,567".
std::string withThousands(unsigned long long n);
// printf-style formatting into a std::string.
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
// Seconds with three significant digits or more: 0.0123, 0.456, 1.23, 45.6, 123.
std::string seconds(double s);

}  // namespace lithoscan::bench
