// PCD, the Point Cloud Library's format (pointclouds.org, "The PCD (Point Cloud Data) file
// format", v0.7): header lines VERSION, FIELDS, SIZE, TYPE (F float, I signed, U unsigned),
// COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, then DATA ascii (one point per line) or binary
// (points stored one after another, fields in order, little endian as PCL writes them on every
// platform it runs on). Read: x y z, normal_x normal_y normal_z, rgb or rgba (a packed
// 0x00RRGGBB word, stored as a float or as a uint) and intensity; other fields are skipped.
// Points with a NaN coordinate (the holes of an organised cloud) are dropped. DATA
// binary_compressed (LZF) is refused with a clear message.
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "io/byte_order.h"
#include "io/file_bytes.h"
#include "io/formats.h"
#include "io/memory_hint.h"
#include "io/text_output.h"
#include "io/text_scanner.h"

namespace lithoscan::io {
namespace {

enum class Use : std::uint8_t { Skip, X, Y, Z, NX, NY, NZ, Rgb, Intensity };

struct PcdField {
    std::string name;
    char type = 'F';
    std::size_t size = 4;
    std::size_t count = 1;
    std::size_t offset = 0;  // within a binary point
    Use use = Use::Skip;
};

struct PcdHeader {
    std::vector<PcdField> fields;
    std::uint64_t points = 0;
    bool binary = false;
    std::size_t pointSize = 0;
    std::size_t bodyOffset = 0;
    std::uint64_t bodyFirstLine = 0;
};

std::uint64_t parseCount(std::string_view token, const char* what, const TextScanner& scan) {
    std::int64_t n;
    if (!parseInteger(token, n) || n < 0) scan.fail(std::string("expected a non-negative ") + what + ", found " + quoteToken(token));
    return static_cast<std::uint64_t>(n);
}

PcdHeader parseHeader(std::string_view bytes, const std::filesystem::path& path) {
    TextScanner scan(bytes, path);
    PcdHeader h;
    std::vector<std::string_view> names, sizes, types, counts;
    std::uint64_t width = 0, height = 1, points = 0;
    bool haveWidth = false, havePoints = false, haveData = false;
    std::string_view line;
    while (!haveData) {
        if (!scan.nextLine(line)) {
            if (scan.lineNumber() == 0) throw IoError(path, FileLocation::atLine(1), "the file is empty, expected a PCD header");
            scan.fail("the header ends without a DATA line");
        }
        Tokenizer tokens(line);
        std::string_view key;
        if (!tokens.next(key) || key.starts_with('#')) continue;
        std::vector<std::string_view> values;
        for (std::string_view t; tokens.next(t);) values.push_back(t);
        auto single = [&]() {
            if (values.size() != 1) scan.fail("expected one value after " + std::string(key));
            return values[0];
        };
        if (key == "VERSION") continue;
        if (key == "FIELDS" || key == "COLUMNS") names = values;
        else if (key == "SIZE") sizes = values;
        else if (key == "TYPE") types = values;
        else if (key == "COUNT") counts = values;
        else if (key == "WIDTH") { width = parseCount(single(), "WIDTH", scan); haveWidth = true; }
        else if (key == "HEIGHT") height = parseCount(single(), "HEIGHT", scan);
        else if (key == "POINTS") { points = parseCount(single(), "POINTS", scan); havePoints = true; }
        else if (key == "VIEWPOINT") continue;
        else if (key == "DATA") {
            const std::string_view kind = single();
            if (kind == "binary_compressed") {
                scan.fail("DATA binary_compressed (LZF) is not supported; save the cloud as binary or ascii PCD");
            }
            if (kind != "ascii" && kind != "binary") scan.fail("unknown DATA " + quoteToken(kind) + ", expected ascii or binary");
            h.binary = kind == "binary";
            haveData = true;
        } else {
            scan.fail("unknown PCD header line starting with " + quoteToken(key));
        }
    }
    if (names.empty()) scan.fail("the header has no FIELDS line");
    if (sizes.size() != names.size() || types.size() != names.size() || (!counts.empty() && counts.size() != names.size())) {
        scan.fail("FIELDS names " + std::to_string(names.size()) + " fields, but SIZE, TYPE and COUNT give " +
                  std::to_string(sizes.size()) + ", " + std::to_string(types.size()) + " and " +
                  std::to_string(counts.empty() ? names.size() : counts.size()) + " entries");
    }
    if (!haveWidth) scan.fail("the header has no WIDTH line");
    if (height != 0 && width > std::numeric_limits<std::uint64_t>::max() / height) scan.fail("WIDTH x HEIGHT is too large");
    if (!havePoints) points = width * height;
    if (points != width * height) {
        scan.fail("POINTS " + std::to_string(points) + " differs from WIDTH x HEIGHT = " + std::to_string(width * height));
    }
    h.points = points;
    for (std::size_t i = 0; i < names.size(); ++i) {
        PcdField f;
        f.name = std::string(names[i]);
        if (types[i].size() != 1 || (types[i][0] != 'F' && types[i][0] != 'I' && types[i][0] != 'U')) {
            scan.fail("unknown TYPE " + quoteToken(types[i]) + " of field '" + f.name + "', expected F, I or U");
        }
        f.type = types[i][0];
        f.size = parseCount(sizes[i], "SIZE", scan);
        f.count = counts.empty() ? 1 : parseCount(counts[i], "COUNT", scan);
        const bool sizeOk = f.type == 'F' ? (f.size == 4 || f.size == 8) : (f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8);
        if (!sizeOk) scan.fail("field '" + f.name + "' of TYPE " + f.type + " cannot have SIZE " + std::to_string(f.size));
        if (f.count == 0 || f.count > 1u << 20) scan.fail("field '" + f.name + "' has COUNT " + std::to_string(f.count));
        f.offset = h.pointSize;
        h.pointSize += f.size * f.count;
        h.fields.push_back(std::move(f));
    }
    auto claim = [&](std::string_view name, Use use) {
        for (auto& f : h.fields) {
            if (f.name != name) continue;
            if (f.count != 1) scan.fail("field '" + f.name + "' has COUNT " + std::to_string(f.count) + ", expected 1");
            if ((use == Use::Rgb) && f.size != 4) scan.fail("field '" + f.name + "' must be 4 bytes (packed 0x00RRGGBB)");
            f.use = use;
            return true;
        }
        return false;
    };
    if (!claim("x", Use::X) || !claim("y", Use::Y) || !claim("z", Use::Z)) scan.fail("the cloud lacks a field x, y or z");
    const auto present = [&](std::string_view n) {
        for (const auto& f : h.fields) if (f.name == n) return true;
        return false;
    };
    if (present("normal_x") && present("normal_y") && present("normal_z")) {
        claim("normal_x", Use::NX);
        claim("normal_y", Use::NY);
        claim("normal_z", Use::NZ);
    }
    if (!claim("rgb", Use::Rgb)) claim("rgba", Use::Rgb);
    claim("intensity", Use::Intensity);
    h.bodyOffset = scan.offset();
    h.bodyFirstLine = scan.lineNumber() + 1;
    return h;
}

double loadNumber(const char* p, const PcdField& f, bool swap) noexcept {
    if (f.type == 'F') return f.size == 4 ? double(loadScalar<float>(p, swap)) : loadScalar<double>(p, swap);
    if (f.type == 'I') {
        switch (f.size) {
            case 1: return loadScalar<std::int8_t>(p, swap);
            case 2: return loadScalar<std::int16_t>(p, swap);
            case 4: return loadScalar<std::int32_t>(p, swap);
            default: return static_cast<double>(loadScalar<std::int64_t>(p, swap));
        }
    }
    switch (f.size) {
        case 1: return loadScalar<std::uint8_t>(p, swap);
        case 2: return loadScalar<std::uint16_t>(p, swap);
        case 4: return loadScalar<std::uint32_t>(p, swap);
        default: return static_cast<double>(loadScalar<std::uint64_t>(p, swap));
    }
}

Rgb unpackRgb(std::uint32_t packed) noexcept {
    return {static_cast<std::uint8_t>(packed >> 16), static_cast<std::uint8_t>(packed >> 8), static_cast<std::uint8_t>(packed)};
}

// Gathers the points; a point with a NaN coordinate is dropped as a whole.
class CloudBuilder {
public:
    CloudBuilder(const PcdHeader& h, PointCloud& cloud) : cloud_(cloud) {
        for (const auto& f : h.fields) {
            normals_ |= f.use == Use::NX;
            colors_ |= f.use == Use::Rgb;
            intensity_ |= f.use == Use::Intensity;
        }
        if (normals_) cloud.enableNormals();
        if (colors_) cloud.enableColors();
        if (intensity_) cloud.enableIntensity();
        resizeCloud(cloud, h.points);
    }
    void set(Use use, double v) noexcept {
        switch (use) {
            case Use::X: case Use::Y: case Use::Z: case Use::NX: case Use::NY: case Use::NZ:
                value_[static_cast<int>(use)] = static_cast<float>(v);
                break;
            case Use::Intensity: intensity = static_cast<float>(v); break;
            default: break;
        }
    }
    void setRgb(std::uint32_t packed) noexcept { rgb = unpackRgb(packed); }
    void endPoint() noexcept {
        const float x = value_[1], y = value_[2], z = value_[3];
        if (std::isnan(x) || std::isnan(y) || std::isnan(z)) return;
        cloud_.setPosition(n_, {x, y, z});
        if (normals_) cloud_.setNormal(n_, {value_[4], value_[5], value_[6]});
        if (colors_) cloud_.colors()[n_] = rgb;
        if (intensity_) cloud_.intensity()[n_] = intensity;
        ++n_;
    }
    void finish() { cloud_.resize(n_); }

    Rgb rgb{0, 0, 0};
    float intensity = 0.f;

private:
    PointCloud& cloud_;
    float value_[7] = {};
    std::size_t n_ = 0;
    bool normals_ = false, colors_ = false, intensity_ = false;
};

// A POINTS count larger than the data could hold is refused before the cloud is allocated.
void checkBodyFits(const std::filesystem::path& path, std::string_view bytes, const PcdHeader& h) {
    const std::size_t left = bytes.size() - h.bodyOffset;
    if (h.binary) {
        if (h.points > left / h.pointSize) {
            const std::uint64_t whole = left / h.pointSize;
            throw IoError(path, FileLocation::atByte(h.bodyOffset + whole * h.pointSize),
                          "the header promises " + std::to_string(h.points) + " points of " + std::to_string(h.pointSize) +
                              " bytes, but the data holds " + std::to_string(whole) + " (" + std::to_string(left) + " bytes)");
        }
        return;
    }
    std::size_t values = 0;
    for (const auto& f : h.fields) values += f.count;
    if (h.points > left / (2 * values) + 1) {
        throw IoError(path, FileLocation::atLine(h.bodyFirstLine - 1),
                      "the header promises " + std::to_string(h.points) + " points, but only " + std::to_string(left) +
                          " bytes of data follow");
    }
}

void readBinaryBody(const std::filesystem::path& path, std::string_view bytes, const PcdHeader& h, CloudBuilder& out) {
    const bool swap = needsSwap(true);
    const char* p = bytes.data() + h.bodyOffset;
    for (std::uint64_t i = 0; i < h.points; ++i, p += h.pointSize) {
        for (const auto& f : h.fields) {
            if (f.use == Use::Skip) continue;
            if (f.use == Use::Rgb) out.setRgb(loadScalar<std::uint32_t>(p + f.offset, swap));  // the bits, whatever TYPE says
            else out.set(f.use, loadNumber(p + f.offset, f, swap));
        }
        out.endPoint();
    }
    const std::size_t end = h.bodyOffset + h.points * h.pointSize;
    for (std::size_t i = end; i < bytes.size(); ++i) {
        if (!isBlank(bytes[i]) && bytes[i] != '\n') {
            throw IoError(path, FileLocation::atByte(end), std::to_string(bytes.size() - end) +
                                                              " bytes follow the points the header declares (is POINTS too small?)");
        }
    }
}

void readAsciiBody(const std::filesystem::path& path, std::string_view bytes, const PcdHeader& h, CloudBuilder& out) {
    TextScanner scan(bytes, path, h.bodyOffset, h.bodyFirstLine);
    std::size_t values = 0;
    for (const auto& f : h.fields) values += f.count;
    std::string_view line, token;
    for (std::uint64_t i = 0; i < h.points; ++i) {
        do {
            if (!scan.nextLine(line)) {
                throw IoError(path, FileLocation::atLine(scan.lineNumber() + 1),
                              "the file ends before point " + std::to_string(i) + " of " + std::to_string(h.points));
            }
        } while (Tokenizer(line).atEnd());
        Tokenizer tokens(line);
        for (const auto& f : h.fields) {
            for (std::size_t c = 0; c < f.count; ++c) {
                if (!tokens.next(token)) {
                    scan.fail("point " + std::to_string(i) + " ends before field '" + f.name + "' (expected " +
                              std::to_string(values) + " values)");
                }
                if (f.use == Use::Rgb) {
                    // PCL prints a float rgb as the integer of its bits (pcd_io.cpp, writeASCII);
                    // older writers printed the float itself.
                    std::int64_t bits;
                    float asFloat;
                    if (parseInteger(token, bits) && bits >= 0 && bits <= 0xffffffffll) out.setRgb(static_cast<std::uint32_t>(bits));
                    else if (parseFloat(token, asFloat)) out.setRgb(std::isnan(asFloat) ? 0u : std::bit_cast<std::uint32_t>(asFloat));
                    else scan.fail("expected a packed colour for field '" + f.name + "', found " + quoteToken(token));
                    continue;
                }
                double v;
                if (!parseFloat(token, v)) scan.fail("expected a number for field '" + f.name + "', found " + quoteToken(token));
                out.set(f.use, v);
            }
        }
        if (!tokens.atEnd()) {
            scan.fail("point " + std::to_string(i) + " has more than the " + std::to_string(values) + " values the fields declare");
        }
        out.endPoint();
    }
    while (scan.nextLine(line)) {
        if (!Tokenizer(line).atEnd()) {
            scan.fail("data after the " + std::to_string(h.points) + " points the header declares (is POINTS too small?)");
        }
    }
}

}  // namespace

IndexedMesh readPcd(const std::filesystem::path& path) {
    const FileBytes bytes = readWholeFile(path);
    const PcdHeader header = parseHeader(bytes.view(), path);
    checkBodyFits(path, bytes.view(), header);
    IndexedMesh mesh;
    CloudBuilder builder(header, mesh.vertices);
    if (header.binary) readBinaryBody(path, bytes.view(), header, builder);
    else readAsciiBody(path, bytes.view(), header, builder);
    builder.finish();
    return mesh;
}

void writePcd(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options) {
    validateForWrite(mesh, options);
    const PointCloud& v = mesh.vertices;
    const bool normals = options.writeNormals && v.hasNormals();
    const bool colors = options.writeColors && v.hasColors();
    const bool intensity = options.writeIntensity && v.hasIntensity();
    const bool binary = options.encoding == Encoding::Binary;
    std::string fields = "x y z", sizes = "4 4 4", types = "F F F", counts = "1 1 1";
    auto add = [&](const char* name) {
        fields += std::string(" ") + name;
        sizes += " 4";
        types += " F";
        counts += " 1";
    };
    if (normals) { add("normal_x"); add("normal_y"); add("normal_z"); }
    if (colors) add("rgb");
    if (intensity) add("intensity");
    const std::string n = std::to_string(v.size());
    AtomicFileWriter file(path, options.syncToDisk);
    file.write("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " +
               types + "\nCOUNT " + counts + "\nWIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n +
               "\nDATA " + (binary ? "binary" : "ascii") + "\n");
    auto packed = [&](std::size_t i) {
        const Rgb& c = v.colors()[i];
        return std::uint32_t{c[0]} << 16 | std::uint32_t{c[1]} << 8 | c[2];
    };
    if (binary) {
        const bool swap = needsSwap(true);
        const std::size_t pointSize = 12 + (normals ? 12 : 0) + (colors ? 4 : 0) + (intensity ? 4 : 0);
        const std::size_t perBlock = AtomicFileWriter::kBufferSize / 2 / pointSize;
        for (std::size_t first = 0; first < v.size(); first += perBlock) {
            const std::size_t count = std::min(perBlock, v.size() - first);
            char* p = file.reserve(count * pointSize);
            for (std::size_t i = first; i < first + count; ++i) {
                storeScalar(p, v.xs()[i], swap);
                storeScalar(p + 4, v.ys()[i], swap);
                storeScalar(p + 8, v.zs()[i], swap);
                p += 12;
                if (normals) {
                    storeScalar(p, v.nxs()[i], swap);
                    storeScalar(p + 4, v.nys()[i], swap);
                    storeScalar(p + 8, v.nzs()[i], swap);
                    p += 12;
                }
                if (colors) { storeScalar(p, packed(i), swap); p += 4; }
                if (intensity) { storeScalar(p, v.intensity()[i], swap); p += 4; }
            }
            file.advance(count * pointSize);
        }
    } else {
        TextOut out(file, options.precision);
        for (std::size_t i = 0; i < v.size(); ++i) {
            out.number(v.xs()[i]).put(' ').number(v.ys()[i]).put(' ').number(v.zs()[i]);
            if (normals) out.put(' ').number(v.nxs()[i]).put(' ').number(v.nys()[i]).put(' ').number(v.nzs()[i]);
            if (colors) out.put(' ').integer(packed(i));  // as PCL prints rgb: the integer of its bits
            if (intensity) out.put(' ').number(v.intensity()[i]);
            out.put('\n');
        }
    }
    file.commit();
}

}  // namespace lithoscan::io
