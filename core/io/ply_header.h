// The header of a PLY file (Greg Turk, "The PLY Polygon File Format", 1994; the format as read
// and written by the Stanford ply tools and by rply): "ply", a format line (ascii,
// binary_little_endian or binary_big_endian, version 1.0), then elements with a count and typed
// properties (scalars or lists with a count type), up to "end_header". Type names are the
// original (char, uchar, short, ushort, int, uint, float, double) or the sized ones (int8 ...
// float64).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lithoscan::io {

enum class PlyType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::size_t plyTypeSize(PlyType t) noexcept;
const char* plyTypeName(PlyType t) noexcept;  // the original names: char, uchar, ..., double
bool plyTypeIsInteger(PlyType t) noexcept;
// A binary value of type t at p (byte-swapped when swap) as a double: what the readers convert
// from whatever type a file declares.
double plyLoadAsDouble(const char* p, PlyType t, bool swap) noexcept;
// A colour channel: uchar by convention; float colours (some exporters) are fractions of one.
std::uint8_t plyColorFromValue(double v, PlyType type) noexcept;

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;  // of the value, or of the list items
    bool isList = false;
    PlyType countType = PlyType::UInt8;  // lists only
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
    std::uint64_t line = 0;  // of its "element" line, for messages

    // Index of the property with this name, or -1.
    int find(std::string_view property) const noexcept;
    bool hasLists() const noexcept;
    // Bytes of one binary record: exact when there are no lists, else the least possible
    // (every list empty).
    std::size_t minBinaryRecordSize() const noexcept;
};

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyHeader {
    PlyEncoding encoding = PlyEncoding::Ascii;
    std::vector<PlyElement> elements;
    std::size_t bodyOffset = 0;      // first byte after "end_header" and its line break
    std::uint64_t bodyFirstLine = 0;  // line number of that byte (ascii bodies)
};

// Parses and checks the header; IoError with the line for anything malformed: a missing magic,
// an unknown format or type, a property outside an element, a duplicate name, a list with a
// float count, no end_header.
PlyHeader parsePlyHeader(std::string_view file, const std::filesystem::path& path);

}  // namespace lithoscan::io
