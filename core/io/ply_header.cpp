#include "io/ply_header.h"

#include <array>
#include <cmath>

#include "io/byte_order.h"
#include "io/text_scanner.h"

namespace lithoscan::io {
namespace {

struct TypeName {
    std::string_view name;
    PlyType type;
};

constexpr std::array<TypeName, 16> kTypeNames{{
    {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
    {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
    {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
    {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
    {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
    {"float64", PlyType::Float64},
}};

bool parseType(std::string_view token, PlyType& type) noexcept {
    for (const auto& t : kTypeNames) {
        if (t.name == token) {
            type = t.type;
            return true;
        }
    }
    return false;
}

}  // namespace

std::size_t plyTypeSize(PlyType t) noexcept {
    switch (t) {
        case PlyType::Int8: case PlyType::UInt8: return 1;
        case PlyType::Int16: case PlyType::UInt16: return 2;
        case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
        case PlyType::Float64: return 8;
    }
    return 0;
}

const char* plyTypeName(PlyType t) noexcept {
    switch (t) {
        case PlyType::Int8: return "char";
        case PlyType::UInt8: return "uchar";
        case PlyType::Int16: return "short";
        case PlyType::UInt16: return "ushort";
        case PlyType::Int32: return "int";
        case PlyType::UInt32: return "uint";
        case PlyType::Float32: return "float";
        case PlyType::Float64: return "double";
    }
    return "?";
}

bool plyTypeIsInteger(PlyType t) noexcept { return t != PlyType::Float32 && t != PlyType::Float64; }

int PlyElement::find(std::string_view property) const noexcept {
    for (std::size_t i = 0; i < properties.size(); ++i) {
        if (properties[i].name == property) return static_cast<int>(i);
    }
    return -1;
}

bool PlyElement::hasLists() const noexcept {
    for (const auto& p : properties) {
        if (p.isList) return true;
    }
    return false;
}

std::size_t PlyElement::minBinaryRecordSize() const noexcept {
    std::size_t size = 0;
    for (const auto& p : properties) size += plyTypeSize(p.isList ? p.countType : p.type);
    return size;
}

PlyHeader parsePlyHeader(std::string_view file, const std::filesystem::path& path) {
    TextScanner scan(file, path);
    std::string_view line;
    const bool haveLine = scan.nextLine(line);
    Tokenizer first(line);
    std::string_view magic;
    if (!haveLine || !first.next(magic) || magic != "ply" || !first.atEnd()) {
        throw IoError(path, FileLocation::atLine(1),
                      file.empty() ? "the file is empty, expected a PLY header starting with 'ply'"
                                   : "expected 'ply' as the first line, found " + quoteToken(line));
    }
    PlyHeader header;
    bool haveFormat = false;
    for (;;) {
        if (!scan.nextLine(line)) scan.fail("the header has no 'end_header' line");
        Tokenizer tokens(line);
        std::string_view keyword;
        if (!tokens.next(keyword)) continue;  // blank lines are harmless
        if (keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "end_header") {
            if (!tokens.atEnd()) scan.fail("unexpected text after 'end_header'");
            break;
        }
        if (keyword == "format") {
            std::string_view encoding, version;
            if (haveFormat) scan.fail("a second 'format' line");
            if (!tokens.next(encoding) || !tokens.next(version) || !tokens.atEnd()) {
                scan.fail("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
            }
            if (encoding == "ascii") header.encoding = PlyEncoding::Ascii;
            else if (encoding == "binary_little_endian") header.encoding = PlyEncoding::BinaryLittleEndian;
            else if (encoding == "binary_big_endian") header.encoding = PlyEncoding::BinaryBigEndian;
            else scan.fail("unknown PLY format " + quoteToken(encoding) +
                           ", expected ascii, binary_little_endian or binary_big_endian");
            if (version != "1.0" && version != "1") scan.fail("unsupported PLY version " + quoteToken(version) + ", expected 1.0");
            haveFormat = true;
            continue;
        }
        if (!haveFormat) scan.fail("expected a 'format' line before " + quoteToken(keyword));
        if (keyword == "element") {
            std::string_view name, count;
            std::int64_t n = 0;
            if (!tokens.next(name) || !tokens.next(count) || !tokens.atEnd()) {
                scan.fail("expected 'element <name> <count>'");
            }
            if (!parseInteger(count, n) || n < 0) scan.fail("expected a non-negative element count, found " + quoteToken(count));
            for (const auto& e : header.elements) {
                if (e.name == name) scan.fail("a second element named " + quoteToken(name));
            }
            header.elements.push_back({std::string(name), static_cast<std::uint64_t>(n), {}, scan.lineNumber()});
            continue;
        }
        if (keyword == "property") {
            if (header.elements.empty()) scan.fail("a property before any element");
            PlyProperty prop;
            std::string_view type, name;
            if (!tokens.next(type)) scan.fail("expected 'property <type> <name>'");
            if (type == "list") {
                std::string_view countType, itemType;
                if (!tokens.next(countType) || !tokens.next(itemType) || !tokens.next(name) || !tokens.atEnd()) {
                    scan.fail("expected 'property list <count type> <item type> <name>'");
                }
                if (!parseType(countType, prop.countType)) scan.fail("unknown PLY type " + quoteToken(countType));
                if (!plyTypeIsInteger(prop.countType)) scan.fail("a list count must have an integer type, found " + quoteToken(countType));
                if (!parseType(itemType, prop.type)) scan.fail("unknown PLY type " + quoteToken(itemType));
                prop.isList = true;
            } else {
                if (!parseType(type, prop.type)) scan.fail("unknown PLY type " + quoteToken(type));
                if (!tokens.next(name) || !tokens.atEnd()) scan.fail("expected 'property <type> <name>'");
            }
            prop.name = std::string(name);
            PlyElement& element = header.elements.back();
            if (element.find(name) >= 0) scan.fail("a second property " + quoteToken(name) + " in element " + quoteToken(element.name));
            element.properties.push_back(std::move(prop));
            continue;
        }
        scan.fail("unknown PLY header line starting with " + quoteToken(keyword));
    }
    if (!haveFormat) scan.fail("the header has no 'format' line");
    for (const auto& e : header.elements) {
        if (e.count > 0 && e.properties.empty()) {
            scan.failAt(e.line, "element " + quoteToken(e.name) + " has " + std::to_string(e.count) + " records but no properties");
        }
    }
    header.bodyOffset = scan.offset();
    header.bodyFirstLine = scan.lineNumber() + 1;
    return header;
}

double plyLoadAsDouble(const char* p, PlyType t, bool swap) noexcept {
    switch (t) {
        case PlyType::Int8: return loadScalar<std::int8_t>(p, swap);
        case PlyType::UInt8: return loadScalar<std::uint8_t>(p, swap);
        case PlyType::Int16: return loadScalar<std::int16_t>(p, swap);
        case PlyType::UInt16: return loadScalar<std::uint16_t>(p, swap);
        case PlyType::Int32: return loadScalar<std::int32_t>(p, swap);
        case PlyType::UInt32: return loadScalar<std::uint32_t>(p, swap);
        case PlyType::Float32: return loadScalar<float>(p, swap);
        case PlyType::Float64: return loadScalar<double>(p, swap);
    }
    return 0.0;
}

std::uint8_t plyColorFromValue(double v, PlyType type) noexcept {
    if (!plyTypeIsInteger(type)) v *= 255.0;
    if (!(v > 0.0)) return 0;
    if (v >= 255.0) return 255;
    return static_cast<std::uint8_t>(std::lround(v));
}

}  // namespace lithoscan::io
