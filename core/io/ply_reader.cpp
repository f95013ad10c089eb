// PLY reading (format: see ply_header.h). Elements are read in file order; "vertex" fills the
// cloud (x y z, optional nx ny nz, red green blue, intensity, head), "face" gives polygons from
// "vertex_indices" or "vertex_index", fanned into triangles, and an optional scalar "label";
// every other element and property is walked over, lists included.
//
// Speed: a binary vertex element without lists has fixed-size records, so each wanted
// property is copied out as a column with the type and byte order fixed at compile time, in
// blocks that stay in the cache. Counts are checked against the bytes that follow the header
// before anything is allocated, so a damaged count is an error, not a huge allocation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "io/byte_order.h"
#include "io/file_bytes.h"
#include "io/formats.h"
#include "io/memory_hint.h"
#include "io/ply_header.h"
#include "io/text_scanner.h"

namespace lithoscan::io {
namespace {

enum class Slot : std::uint8_t { Skip, X, Y, Z, NX, NY, NZ, Red, Green, Blue, Intensity, Head, Indices, Label };

// Where the values of a vertex element go.
struct VertexSink {
    float* channel[7] = {};  // indexed by Slot::X to Slot::NZ (1 to 6)
    Rgb* colors = nullptr;
    float* intensity = nullptr;
    Head* heads = nullptr;
};

// Labels stored as floats by some tools: rounded, and clamped so that the range check after
// this sees an out-of-range value rather than the undefined result of llround.
std::int64_t roundedInteger(double v) noexcept {
    if (!(v > -9.0e18)) return std::numeric_limits<std::int64_t>::min();
    if (v > 9.0e18) return std::numeric_limits<std::int64_t>::max();
    return std::llround(v);
}

Head headFromValue(double v) noexcept {
    return v >= 0.0 && v < kHeadCount && v == std::floor(v) ? headFromIndex(static_cast<int>(v)) : Head::Unknown;
}

inline void storeVertexValue(const VertexSink& sink, Slot slot, std::size_t i, double v, PlyType type) noexcept {
    switch (slot) {
        case Slot::X: case Slot::Y: case Slot::Z: case Slot::NX: case Slot::NY: case Slot::NZ:
            sink.channel[static_cast<int>(slot)][i] = static_cast<float>(v);
            break;
        case Slot::Red: sink.colors[i][0] = plyColorFromValue(v, type); break;
        case Slot::Green: sink.colors[i][1] = plyColorFromValue(v, type); break;
        case Slot::Blue: sink.colors[i][2] = plyColorFromValue(v, type); break;
        case Slot::Intensity: sink.intensity[i] = static_cast<float>(v); break;
        case Slot::Head: sink.heads[i] = headFromValue(v); break;
        default: break;
    }
}

std::int64_t loadAsInteger(const char* p, PlyType t, bool swap) noexcept {
    switch (t) {
        case PlyType::Int8: return loadScalar<std::int8_t>(p, swap);
        case PlyType::UInt8: return loadScalar<std::uint8_t>(p, swap);
        case PlyType::Int16: return loadScalar<std::int16_t>(p, swap);
        case PlyType::UInt16: return loadScalar<std::uint16_t>(p, swap);
        case PlyType::Int32: return loadScalar<std::int32_t>(p, swap);
        case PlyType::UInt32: return loadScalar<std::uint32_t>(p, swap);
        default: return 0;  // float indices and counts are refused before reading
    }
}

// One property of a fixed-size binary record, copied out for records [0, n) of a block.
template <class T, bool Swap, class Store>
void copyColumn(const char* first, std::size_t stride, std::size_t n, Store store) {
    for (std::size_t i = 0; i < n; ++i) {
        T v;
        std::memcpy(&v, first + i * stride, sizeof(T));
        if constexpr (Swap) v = byteSwapped(v);
        store(i, v);
    }
}

template <bool Swap, class Store>
void copyColumnOfType(PlyType t, const char* first, std::size_t stride, std::size_t n, Store store) {
    switch (t) {
        case PlyType::Int8: copyColumn<std::int8_t, Swap>(first, stride, n, store); break;
        case PlyType::UInt8: copyColumn<std::uint8_t, Swap>(first, stride, n, store); break;
        case PlyType::Int16: copyColumn<std::int16_t, Swap>(first, stride, n, store); break;
        case PlyType::UInt16: copyColumn<std::uint16_t, Swap>(first, stride, n, store); break;
        case PlyType::Int32: copyColumn<std::int32_t, Swap>(first, stride, n, store); break;
        case PlyType::UInt32: copyColumn<std::uint32_t, Swap>(first, stride, n, store); break;
        case PlyType::Float32: copyColumn<float, Swap>(first, stride, n, store); break;
        case PlyType::Float64: copyColumn<double, Swap>(first, stride, n, store); break;
    }
}

template <class Store>
void copyColumnOfType(PlyType t, bool swap, const char* first, std::size_t stride, std::size_t n, Store store) {
    if (swap) copyColumnOfType<true>(t, first, stride, n, store);
    else copyColumnOfType<false>(t, first, stride, n, store);
}

class PlyReader {
public:
    PlyReader(const std::filesystem::path& path, const FileBytes& bytes, const PlyHeader& header)
        : path_(path), bytes_(bytes.view()), header_(header),
          swap_(header.encoding != PlyEncoding::Ascii && needsSwap(header.encoding == PlyEncoding::BinaryLittleEndian)),
          scan_(bytes_, path, header.bodyOffset, header.bodyFirstLine) {}

    IndexedMesh read() {
        const PlyElement* vertex = nullptr;
        for (const auto& e : header_.elements) {
            if (e.name == "vertex") vertex = &e;
        }
        if (!vertex) failAtHeader(1, "the header declares no 'vertex' element");
        if (vertex->count > std::numeric_limits<std::uint32_t>::max()) {
            failAtHeader(vertex->line, "the header declares " + std::to_string(vertex->count) +
                                           " vertices, more than the 4294967295 a mesh can index");
        }
        vertexCount_ = vertex->count;

        std::size_t offset = header_.bodyOffset;
        for (const auto& e : header_.elements) {
            checkCountAgainstSize(e, offset);
            if (&e == vertex) offset = readVertices(e, offset);
            else if (e.name == "face") offset = readFaces(e, offset);
            else offset = skipElement(e, offset);
        }
        checkNothingFollows(offset);
        return std::move(mesh_);
    }

private:
    bool ascii() const noexcept { return header_.encoding == PlyEncoding::Ascii; }

    [[noreturn]] void failAtHeader(std::uint64_t line, const std::string& message) const {
        throw IoError(path_, FileLocation::atLine(line), message);
    }
    [[noreturn]] void failAtByte(std::size_t offset, const std::string& message) const {
        throw IoError(path_, FileLocation::atByte(offset), message);
    }
    std::string recordName(const PlyElement& e, std::uint64_t i) const {
        return e.name + " " + std::to_string(i) + " of " + std::to_string(e.count);
    }

    // A count larger than the rest of the file could hold is refused before allocating for it.
    void checkCountAgainstSize(const PlyElement& e, std::size_t offset) const {
        const std::size_t left = offset <= bytes_.size() ? bytes_.size() - offset : 0;
        if (ascii()) {
            // Each value takes at least one character and one separator.
            const std::uint64_t least = 2 * e.properties.size();
            if (least > 0 && e.count > left / least + 1) {
                failAtHeader(e.line, "the header declares " + std::to_string(e.count) + " '" + e.name +
                                         "' records, but only " + std::to_string(left) + " bytes follow");
            }
            return;
        }
        const std::size_t least = e.minBinaryRecordSize();
        if (least > 0 && e.count > left / least) {
            const std::uint64_t fit = left / least;
            failAtByte(offset + fit * (e.hasLists() ? 0 : least),
                       (e.hasLists() ? "the file ends before " : "the file ends inside ") +
                           recordName(e, fit) + ": the header declares " + std::to_string(e.count) + " '" +
                           e.name + "' records of " + (e.hasLists() ? "at least " : "") +
                           std::to_string(least) + " bytes, but only " + std::to_string(left) +
                           " bytes follow byte " + std::to_string(offset));
        }
    }

    // ---- vertices ----------------------------------------------------------------------

    std::vector<Slot> vertexSlots(const PlyElement& e) {
        std::vector<Slot> slots(e.properties.size(), Slot::Skip);
        auto scalar = [&](std::initializer_list<const char*> names) -> int {
            for (const char* name : names) {
                const int i = e.find(name);
                if (i >= 0 && !e.properties[i].isList) return i;
            }
            return -1;
        };
        const int x = scalar({"x"}), y = scalar({"y"}), z = scalar({"z"});
        if (x < 0 || y < 0 || z < 0) {
            failAtHeader(e.line, "the 'vertex' element lacks a scalar property '" +
                                     std::string(x < 0 ? "x" : y < 0 ? "y" : "z") + "'");
        }
        slots[x] = Slot::X; slots[y] = Slot::Y; slots[z] = Slot::Z;
        PointCloud& cloud = mesh_.vertices;
        const int nx = scalar({"nx"}), ny = scalar({"ny"}), nz = scalar({"nz"});
        if (nx >= 0 && ny >= 0 && nz >= 0) {
            slots[nx] = Slot::NX; slots[ny] = Slot::NY; slots[nz] = Slot::NZ;
            cloud.enableNormals();
        }
        const int r = scalar({"red", "diffuse_red"}), g = scalar({"green", "diffuse_green"}),
                  b = scalar({"blue", "diffuse_blue"});
        if (r >= 0 && g >= 0 && b >= 0) {
            slots[r] = Slot::Red; slots[g] = Slot::Green; slots[b] = Slot::Blue;
            cloud.enableColors();
        }
        if (const int i = scalar({"intensity", "scalar_intensity"}); i >= 0) {
            slots[i] = Slot::Intensity;
            cloud.enableIntensity();
        }
        if (const int h = scalar({"head"}); h >= 0) {
            slots[h] = Slot::Head;
            cloud.enableHeads();
        }
        return slots;
    }

    VertexSink vertexSink() {
        PointCloud& c = mesh_.vertices;
        VertexSink sink;
        sink.channel[static_cast<int>(Slot::X)] = c.xs().data();
        sink.channel[static_cast<int>(Slot::Y)] = c.ys().data();
        sink.channel[static_cast<int>(Slot::Z)] = c.zs().data();
        if (c.hasNormals()) {
            sink.channel[static_cast<int>(Slot::NX)] = c.nxs().data();
            sink.channel[static_cast<int>(Slot::NY)] = c.nys().data();
            sink.channel[static_cast<int>(Slot::NZ)] = c.nzs().data();
        }
        if (c.hasColors()) sink.colors = c.colors().data();
        if (c.hasIntensity()) sink.intensity = c.intensity().data();
        if (c.hasHeads()) sink.heads = c.heads().data();
        return sink;
    }

    std::size_t readVertices(const PlyElement& e, std::size_t offset) {
        const std::vector<Slot> slots = vertexSlots(e);
        resizeCloud(mesh_.vertices, e.count);
        const VertexSink sink = vertexSink();
        if (ascii()) {
            readAsciiRecords(e, [&](std::uint64_t i, std::size_t p, std::string_view token) {
                const PlyType type = e.properties[p].type;
                const Slot slot = slots[p];
                if (slot >= Slot::X && slot <= Slot::NZ && type == PlyType::Float32) {
                    // Parsed as float directly: the printed float comes back exactly.
                    float v;
                    if (!parseFloat(token, v)) badAsciiValue(e, p, token);
                    sink.channel[static_cast<int>(slot)][i] = v;
                    return;
                }
                storeVertexValue(sink, slot, i, parseAsciiValue(e, p, type, token), type);
            });
            return offset;
        }
        if (!e.hasLists()) return readFixedVertices(e, slots, sink, offset);
        // Lists in a vertex element are rare: walk record by record.
        return walkBinaryRecords(e, offset, [&](std::uint64_t i, std::size_t p, const char* at) {
            if (slots[p] != Slot::Skip) storeVertexValue(sink, slots[p], i, plyLoadAsDouble(at, e.properties[p].type, swap_), e.properties[p].type);
        });
    }

    std::size_t readFixedVertices(const PlyElement& e, const std::vector<Slot>& slots, const VertexSink& sink,
                                  std::size_t offset) {
        const std::size_t stride = e.minBinaryRecordSize();
        std::vector<std::size_t> at(e.properties.size());
        for (std::size_t p = 0, o = 0; p < e.properties.size(); ++p) {
            at[p] = o;
            o += plyTypeSize(e.properties[p].type);
        }
        // Blocks of records small enough that the columns of a block share the cache.
        constexpr std::size_t kBlock = 8192;
        const char* base = bytes_.data() + offset;
        for (std::size_t first = 0; first < e.count; first += kBlock) {
            const std::size_t n = std::min<std::size_t>(kBlock, e.count - first);
            const char* block = base + first * stride;
            for (std::size_t p = 0; p < slots.size(); ++p) {
                const Slot slot = slots[p];
                if (slot == Slot::Skip) continue;
                const PlyType type = e.properties[p].type;
                const char* column = block + at[p];
                if (slot >= Slot::X && slot <= Slot::NZ) {
                    float* out = sink.channel[static_cast<int>(slot)] + first;
                    copyColumnOfType(type, swap_, column, stride, n, [out](std::size_t i, auto v) { out[i] = static_cast<float>(v); });
                } else {
                    copyColumnOfType(type, swap_, column, stride, n, [&, first](std::size_t i, auto v) {
                        storeVertexValue(sink, slot, first + i, static_cast<double>(v), type);
                    });
                }
            }
        }
        return offset + e.count * stride;
    }

    // ---- faces -------------------------------------------------------------------------

    std::size_t readFaces(const PlyElement& e, std::size_t offset) {
        std::vector<Slot> slots(e.properties.size(), Slot::Skip);
        int indices = e.find("vertex_indices");
        if (indices < 0) indices = e.find("vertex_index");
        if (indices < 0 || !e.properties[indices].isList) {
            failAtHeader(e.line, "the 'face' element lacks a list property 'vertex_indices'");
        }
        if (!plyTypeIsInteger(e.properties[indices].type)) {
            failAtHeader(e.line, "face vertex indices must have an integer type, found '" +
                                     std::string(plyTypeName(e.properties[indices].type)) + "'");
        }
        slots[indices] = Slot::Indices;
        const int label = e.find("label");
        const bool labels = label >= 0 && !e.properties[label].isList;
        if (labels) slots[label] = Slot::Label;

        mesh_.triangles.reserve(mesh_.triangles.size() + e.count);
        prefaultCapacity(mesh_.triangles);
        if (labels) {
            mesh_.faceLabels.reserve(mesh_.faceLabels.size() + e.count);
            prefaultCapacity(mesh_.faceLabels);
        }
        std::vector<std::uint32_t> polygon;
        std::int32_t faceLabel = kLabelNone;

        // Polygons are collected while a record is read and fanned when it is complete, so the
        // label may come before or after the indices.
        auto finishFace = [&](std::uint64_t f, auto&& fail) {
            if (polygon.size() < 3) fail(f, "has " + std::to_string(polygon.size()) + " vertices, expected at least 3");
            for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
                mesh_.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
                if (labels) mesh_.faceLabels.push_back(faceLabel);
            }
            polygon.clear();
        };
        auto checkIndex = [&](std::int64_t v, auto&& fail, std::uint64_t f) {
            if (v < 0 || static_cast<std::uint64_t>(v) >= vertexCount_) {
                fail(f, "refers to vertex " + std::to_string(v) + ", but there are " + std::to_string(vertexCount_) +
                            " vertices (indices 0 to " + std::to_string(static_cast<std::int64_t>(vertexCount_) - 1) + ")");
            }
            polygon.push_back(static_cast<std::uint32_t>(v));
        };
        auto checkLabel = [&](std::int64_t v, auto&& fail, std::uint64_t f) {
            if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max()) {
                fail(f, "has label " + std::to_string(v) + ", outside the 32-bit range");
            }
            faceLabel = static_cast<std::int32_t>(v);
        };

        if (ascii()) {
            auto fail = [&](std::uint64_t f, const std::string& what) -> void {
                scan_.fail("face " + std::to_string(f) + " " + what);
            };
            readAsciiRecords(
                e,
                [&](std::uint64_t f, std::size_t p, std::string_view token) {
                    const PlyType type = e.properties[p].type;
                    const double v = parseAsciiValue(e, p, type, token);
                    if (slots[p] == Slot::Indices) checkIndex(static_cast<std::int64_t>(v), fail, f);
                    else if (slots[p] == Slot::Label) checkLabel(roundedInteger(v), fail, f);
                },
                [&](std::uint64_t f) { finishFace(f, fail); });
            return offset;
        }

        std::size_t faceStart = offset;
        auto fail = [&](std::uint64_t f, const std::string& what) -> void {
            failAtByte(faceStart, "face " + std::to_string(f) + " " + what);
        };
        return walkBinaryRecords(
            e, offset,
            [&](std::uint64_t f, std::size_t p, const char* at) {
                const PlyType type = e.properties[p].type;
                if (slots[p] == Slot::Indices) checkIndex(loadAsInteger(at, type, swap_), fail, f);
                else if (slots[p] == Slot::Label) {
                    checkLabel(plyTypeIsInteger(type) ? loadAsInteger(at, type, swap_)
                                                      : roundedInteger(plyLoadAsDouble(at, type, swap_)),
                               fail, f);
                }
            },
            [&](std::uint64_t f) { finishFace(f, fail); },
            [&](std::size_t start) { faceStart = start; });
    }

    // ---- generic walkers ---------------------------------------------------------------

    std::size_t skipElement(const PlyElement& e, std::size_t offset) {
        if (ascii()) {
            readAsciiRecords(e, [&](std::uint64_t, std::size_t p, std::string_view token) {
                (void)parseAsciiValue(e, p, e.properties[p].type, token);
            });
            return offset;
        }
        if (!e.hasLists()) return offset + e.count * e.minBinaryRecordSize();  // checked to fit
        return walkBinaryRecords(e, offset, [](std::uint64_t, std::size_t, const char*) {});
    }

    // Calls value(record, property, pointer) for every scalar and list item, then end(record).
    template <class Value, class End = void (*)(std::uint64_t), class Start = void (*)(std::size_t)>
    std::size_t walkBinaryRecords(const PlyElement& e, std::size_t offset, Value&& value,
                                  End&& end = [](std::uint64_t) {}, Start&& start = [](std::size_t) {}) {
        const char* data = bytes_.data();
        const std::size_t size = bytes_.size();
        for (std::uint64_t r = 0; r < e.count; ++r) {
            const std::size_t recordStart = offset;
            start(recordStart);
            for (std::size_t p = 0; p < e.properties.size(); ++p) {
                const PlyProperty& prop = e.properties[p];
                const std::size_t itemSize = plyTypeSize(prop.type);
                if (!prop.isList) {
                    if (size - offset < itemSize) cutOff(e, r, recordStart, offset);
                    value(r, p, data + offset);
                    offset += itemSize;
                    continue;
                }
                const std::size_t countSize = plyTypeSize(prop.countType);
                if (size - offset < countSize) cutOff(e, r, recordStart, offset);
                const std::int64_t n = loadAsInteger(data + offset, prop.countType, swap_);
                if (n < 0) failAtByte(offset, e.name + " " + std::to_string(r) + " has a list '" + prop.name + "' of " + std::to_string(n) + " items");
                offset += countSize;
                if (static_cast<std::uint64_t>(n) > (size - offset) / itemSize) cutOff(e, r, recordStart, offset);
                for (std::int64_t k = 0; k < n; ++k, offset += itemSize) value(r, p, data + offset);
            }
            end(r);
        }
        return offset;
    }

    [[noreturn]] void cutOff(const PlyElement& e, std::uint64_t r, std::size_t recordStart, std::size_t at) const {
        failAtByte(recordStart, recordName(e, r) + " is cut off: the file ends at byte " + std::to_string(bytes_.size()) +
                                    " (needed more after byte " + std::to_string(at) + ")");
    }

    // One record per line: calls value(record, property, token) for every scalar and list
    // item, then end(record).
    template <class Value, class End = void (*)(std::uint64_t)>
    void readAsciiRecords(const PlyElement& e, Value&& value, End&& end = [](std::uint64_t) {}) {
        std::string_view line;
        for (std::uint64_t r = 0; r < e.count; ++r) {
            do {
                if (!scan_.nextLine(line)) {
                    throw IoError(path_, FileLocation::atLine(scan_.lineNumber() + 1),
                                  "the file ends before " + recordName(e, r));
                }
            } while (Tokenizer(line).atEnd());  // blank lines between records are harmless
            Tokenizer tokens(line);
            std::string_view token;
            for (std::size_t p = 0; p < e.properties.size(); ++p) {
                const PlyProperty& prop = e.properties[p];
                if (!tokens.next(token)) missingValue(e, r, p);
                if (!prop.isList) {
                    value(r, p, token);
                    continue;
                }
                const double count = parseAsciiValue(e, p, prop.countType, token);
                if (count < 0) scan_.fail(recordName(e, r) + " has a list '" + prop.name + "' of " + std::to_string(static_cast<std::int64_t>(count)) + " items");
                for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(count); ++k) {
                    if (!tokens.next(token)) scan_.fail(recordName(e, r) + ": the list '" + prop.name + "' promises " + std::to_string(static_cast<std::uint64_t>(count)) + " items, the line ends after " + std::to_string(k));
                    value(r, p, token);
                }
            }
            if (!tokens.atEnd()) {
                scan_.fail(recordName(e, r) + " has more values than its " + std::to_string(e.properties.size()) +
                           " properties, starting at " + quoteToken(tokens.rest()));
            }
            end(r);
        }
    }

    [[noreturn]] void missingValue(const PlyElement& e, std::uint64_t r, std::size_t p) const {
        scan_.fail(recordName(e, r) + " ends before its property '" + e.properties[p].name + "' (expected " +
                   std::to_string(e.properties.size()) + " properties)");
    }
    [[noreturn]] void badAsciiValue(const PlyElement& e, std::size_t p, std::string_view token) const {
        scan_.fail("expected a " + std::string(plyTypeName(e.properties[p].type)) + " for property '" +
                   e.properties[p].name + "' of '" + e.name + "', found " + quoteToken(token));
    }

    // An ascii value checked against its declared type (an int property holds no "2.5").
    double parseAsciiValue(const PlyElement& e, std::size_t p, PlyType type, std::string_view token) const {
        if (!plyTypeIsInteger(type)) {
            double v;
            if (!parseFloat(token, v)) badAsciiValue(e, p, token);
            return v;
        }
        std::int64_t v;
        if (!parseInteger(token, v)) badAsciiValue(e, p, token);
        std::int64_t lo = 0, hi = 0;
        switch (type) {
            case PlyType::Int8: lo = INT8_MIN; hi = INT8_MAX; break;
            case PlyType::UInt8: hi = UINT8_MAX; break;
            case PlyType::Int16: lo = INT16_MIN; hi = INT16_MAX; break;
            case PlyType::UInt16: hi = UINT16_MAX; break;
            case PlyType::Int32: lo = INT32_MIN; hi = INT32_MAX; break;
            default: hi = UINT32_MAX; break;
        }
        if (v < lo || v > hi) {
            scan_.fail("value " + std::to_string(v) + " of property '" + e.properties[p].name + "' is outside the range of " +
                       plyTypeName(type));
        }
        return static_cast<double>(v);
    }

    void checkNothingFollows(std::size_t offset) {
        if (ascii()) {
            std::string_view line;
            while (scan_.nextLine(line)) {
                if (!Tokenizer(line).atEnd()) {
                    scan_.fail("data after the last element the header declares, starting with " + quoteToken(line) +
                               " (are the counts in the header too small?)");
                }
            }
            return;
        }
        // A trailing line break is tolerated; anything else means the header's counts are too
        // small, and reading on would silently drop data.
        for (std::size_t i = offset; i < bytes_.size(); ++i) {
            if (!isBlank(bytes_[i]) && bytes_[i] != '\n') {
                failAtByte(offset, std::to_string(bytes_.size() - offset) +
                                       " bytes follow the last element the header declares (are its counts too small?)");
            }
        }
    }

    const std::filesystem::path& path_;
    std::string_view bytes_;
    const PlyHeader& header_;
    bool swap_;
    TextScanner scan_;
    std::uint64_t vertexCount_ = 0;
    IndexedMesh mesh_;
};

}  // namespace

IndexedMesh readPly(const std::filesystem::path& path) {
    const FileBytes bytes = readWholeFile(path);
    const PlyHeader header = parsePlyHeader(bytes.view(), path);
    return PlyReader(path, bytes, header).read();
}

}  // namespace lithoscan::io
