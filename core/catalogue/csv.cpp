// CSV reading and writing (csv.h).
#include "catalogue/csv.h"

#include <fstream>
#include <sstream>

#include "base/error.h"

namespace lithoscan::cat {
namespace {

char detectDelimiter(const std::string& text) {
    const std::string firstLine = text.substr(0, text.find('\n'));
    std::size_t comma = 0, semicolon = 0, tab = 0;
    bool quoted = false;
    for (char ch : firstLine) {
        if (ch == '"') quoted = !quoted;
        if (quoted) continue;
        comma += ch == ',';
        semicolon += ch == ';';
        tab += ch == '\t';
    }
    if (tab > comma && tab > semicolon) return '\t';
    if (semicolon > comma) return ';';
    return ',';
}

}  // namespace

CsvTable parseCsv(const std::string& input, const std::filesystem::path& name) {
    std::string text = input;
    if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
    CsvTable table;
    table.delimiter = detectDelimiter(text);
    std::vector<std::vector<std::string>> records;
    std::vector<std::uint64_t> recordLines;
    std::vector<std::string> record;
    std::string field;
    bool quoted = false, fieldStarted = false, afterQuote = false;
    std::uint64_t line = 1, recordLine = 1;
    const auto endField = [&] {
        record.push_back(std::move(field));
        field.clear();
        fieldStarted = afterQuote = false;
    };
    const auto endRecord = [&] {
        endField();
        const bool blank = record.size() == 1 && record[0].empty();
        if (!blank) {
            records.push_back(std::move(record));
            recordLines.push_back(recordLine);
        }
        record.clear();
    };
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char ch = text[i];
        if (quoted) {
            if (ch == '"') {
                if (i + 1 < text.size() && text[i + 1] == '"') {
                    field += '"';
                    ++i;
                } else {
                    quoted = false;
                    afterQuote = true;
                }
            } else {
                if (ch == '\n') ++line;
                field += ch;
            }
            continue;
        }
        if (ch == '"' && !fieldStarted) {
            quoted = fieldStarted = true;
        } else if (ch == table.delimiter) {
            endField();
        } else if (ch == '\n' || ch == '\r') {
            if (ch == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
            endRecord();
            recordLine = ++line;
        } else {
            if (afterQuote) throw IoError(name, FileLocation::atLine(line), "text after a closing quote (a quote inside a field must be doubled)");
            field += ch;
            fieldStarted = true;
        }
    }
    if (quoted) throw IoError(name, FileLocation::atLine(recordLine), "a quoted field is never closed");
    if (!field.empty() || !record.empty()) endRecord();
    if (records.empty()) throw IoError(name, "the CSV file is empty (a header line naming the columns is needed)");
    table.header = std::move(records.front());
    for (std::size_t r = 1; r < records.size(); ++r) {
        auto& row = records[r];
        if (row.size() > table.header.size()) {
            throw IoError(name, FileLocation::atLine(recordLines[r]),
                          std::to_string(row.size()) + " fields, but the header names " + std::to_string(table.header.size()) + " columns");
        }
        row.resize(table.header.size());
        table.rows.push_back(std::move(row));
    }
    return table;
}

CsvTable readCsv(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path, "cannot open the CSV file");
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad()) throw IoError(path, "cannot read the CSV file");
    return parseCsv(s.str(), path);
}

std::string csvField(const std::string& value, char delimiter) {
    if (value.find_first_of(std::string("\"\r\n") + delimiter) == std::string::npos) return value;
    std::string out = "\"";
    for (char ch : value) {
        if (ch == '"') out += '"';
        out += ch;
    }
    return out + "\"";
}

std::string formatCsv(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
    std::string out;
    const auto line = [&](const std::vector<std::string>& fields) {
        for (std::size_t i = 0; i < fields.size(); ++i) {
            if (i) out += ',';
            out += csvField(fields[i]);
        }
        out += "\r\n";
    };
    line(header);
    for (const auto& r : rows) line(r);
    return out;
}

}  // namespace lithoscan::cat
