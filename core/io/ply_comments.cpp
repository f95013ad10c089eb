// Comments and face colours of a PLY file (ply_comments.h). The header is parsed by
// parsePlyHeader (which checks it); the body is walked element by element with the property
// types the header gives, binary (either byte order) or ascii, keeping only the face colours.
#include "io/ply_comments.h"

#include <cmath>
#include <string>

#include "base/error.h"
#include "io/byte_order.h"
#include "io/file_bytes.h"
#include "io/ply_header.h"
#include "io/text_scanner.h"

namespace lithoscan::io {
namespace {

// The face element's colour properties (red, green, blue: indices into its properties).
struct FaceColorSlots {
    int channel[3] = {-1, -1, -1};
    int indices = -1;
    bool present() const noexcept { return channel[0] >= 0 && channel[1] >= 0 && channel[2] >= 0 && indices >= 0; }
};

FaceColorSlots faceColorSlots(const PlyElement& face) {
    FaceColorSlots s;
    const char* names[3] = {"red", "green", "blue"};
    for (int k = 0; k < 3; ++k) {
        const int i = face.find(names[k]);
        if (i >= 0 && !face.properties[i].isList) s.channel[k] = i;
    }
    s.indices = face.find("vertex_indices");
    if (s.indices < 0) s.indices = face.find("vertex_index");
    if (s.indices >= 0 && !face.properties[s.indices].isList) s.indices = -1;
    return s;
}

// Collects one record's values of a face element and appends its colour once per triangle.
struct FaceRecord {
    const FaceColorSlots& slots;
    std::vector<Rgb>& out;
    double value[3] = {0, 0, 0};
    std::uint64_t corners = 0;

    void finish(const PlyElement& face) {
        Rgb c;
        for (int k = 0; k < 3; ++k) c[k] = plyColorFromValue(value[k], face.properties[slots.channel[k]].type);
        for (std::uint64_t t = 2; t < corners; ++t) out.push_back(c);
        corners = 0;
    }
    void scalar(int property, double v) {
        for (int k = 0; k < 3; ++k)
            if (slots.channel[k] == property) value[k] = v;
    }
};

class BodyWalker {
public:
    BodyWalker(const std::filesystem::path& path, std::string_view bytes, const PlyHeader& header)
        : path_(path), bytes_(bytes), header_(header),
          swap_(header.encoding != PlyEncoding::Ascii && needsSwap(header.encoding == PlyEncoding::BinaryLittleEndian)),
          scan_(bytes, path, header.bodyOffset, header.bodyFirstLine), tokens_({}) {}

    std::vector<Rgb> faceColors() {
        std::vector<Rgb> colors;
        std::size_t offset = header_.bodyOffset;
        for (const PlyElement& e : header_.elements) {
            const FaceColorSlots slots = e.name == "face" ? faceColorSlots(e) : FaceColorSlots{};
            if (e.name == "face" && !slots.present()) return {};
            FaceRecord record{slots, colors};
            const bool wanted = slots.present();
            for (std::uint64_t r = 0; r < e.count; ++r) {
                for (std::size_t p = 0; p < e.properties.size(); ++p) {
                    const PlyProperty& prop = e.properties[p];
                    if (prop.isList) {
                        const auto n = static_cast<std::uint64_t>(value(prop.countType, offset));
                        for (std::uint64_t i = 0; i < n; ++i) (void)value(prop.type, offset);
                        if (wanted && static_cast<int>(p) == slots.indices) record.corners = n;
                    } else {
                        const double v = value(prop.type, offset);
                        if (wanted) record.scalar(static_cast<int>(p), v);
                    }
                }
                if (wanted) record.finish(e);
            }
            if (wanted) return colors;
        }
        return {};
    }

private:
    // The next value of the body: from the bytes at offset (binary) or the next token (ascii).
    double value(PlyType type, std::size_t& offset) {
        if (header_.encoding == PlyEncoding::Ascii) {
            std::string_view token;
            while (!tokens_.next(token)) {
                std::string_view line;
                if (!scan_.nextLine(line)) throw IoError(path_, FileLocation::atLine(scan_.lineNumber()), "the file ends inside its body");
                tokens_ = Tokenizer(line);
            }
            double v = 0;
            if (!parseFloat(token, v)) scan_.fail("expected a number, found " + quoteToken(token));
            return v;
        }
        const std::size_t size = plyTypeSize(type);
        if (offset > bytes_.size() || bytes_.size() - offset < size) {
            throw IoError(path_, FileLocation::atByte(offset), "the file ends inside its body");
        }
        const double v = plyLoadAsDouble(bytes_.data() + offset, type, swap_);
        offset += size;
        return v;
    }

    const std::filesystem::path& path_;
    std::string_view bytes_;
    const PlyHeader& header_;
    bool swap_;
    TextScanner scan_;
    Tokenizer tokens_;
};

}  // namespace

std::vector<std::string> readPlyComments(const std::filesystem::path& path) {
    const FileBytes file = readWholeFile(path);
    const PlyHeader header = parsePlyHeader(file.view(), path);
    TextScanner scan(file.view().substr(0, header.bodyOffset), path);
    std::vector<std::string> comments;
    for (std::string_view line; scan.nextLine(line);) {
        Tokenizer tokens(line);
        std::string_view keyword;
        if (!tokens.next(keyword) || keyword != "comment") continue;
        // The keyword and one blank after it; further blanks belong to the comment.
        std::string_view text = line.substr(line.find("comment") + 7);
        if (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
        comments.emplace_back(text);
    }
    return comments;
}

std::vector<Rgb> readPlyFaceColors(const std::filesystem::path& path) {
    const FileBytes file = readWholeFile(path);
    const PlyHeader header = parsePlyHeader(file.view(), path);
    return BodyWalker(path, file.view(), header).faceColors();
}

}  // namespace lithoscan::io
