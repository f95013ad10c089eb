// CSV as labs keep their find registers (RFC 4180: quoted fields with doubled quotes and line
// breaks inside quotes), with the delimiter found from the header line (comma, semicolon as
// European spreadsheets write it, or tab) and a UTF-8 byte-order mark skipped. Qt-free.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace lithoscan::cat {

struct CsvTable {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;  // each as long as the header
    char delimiter = ',';
};

// IoError with the line number for an unclosed quote or a row with more fields than the header.
// Short rows are padded with empty fields; blank lines are skipped.
CsvTable readCsv(const std::filesystem::path& path);
CsvTable parseCsv(const std::string& text, const std::filesystem::path& nameForMessages);

// One field, quoted when it holds the delimiter, a quote or a line break.
std::string csvField(const std::string& value, char delimiter = ',');
// A whole table; rows end with \r\n as RFC 4180 has it.
std::string formatCsv(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);

}  // namespace lithoscan::cat
