// XYZ, TXT and CSV point lists: one point per line, "x y z" or "x y z nx ny nz", the numbers
// separated by spaces, tabs or commas (the de-facto format that CloudCompare, MeshLab and most
// scanner software read and write; there is no formal specification). '#' and '//' start a
// comment; blank lines are skipped. All data lines have the same count, 3 or 6. A first line
// that only names the columns ("x,y,z" or "x y z nx ny nz", as spreadsheets export it) is a
// header; any other word is an error with its line number.
#include <array>
#include <cmath>
#include <string>

#include "io/atomic_file.h"
#include "io/file_bytes.h"
#include "io/formats.h"
#include "io/memory_hint.h"
#include "io/text_output.h"
#include "io/text_scanner.h"

namespace lithoscan::io {
namespace {

// The part of a line before a comment.
std::string_view withoutComment(std::string_view line) noexcept {
    for (std::size_t i = 0; i < line.size(); ++i) {
        if (line[i] == '#' || (line[i] == '/' && i + 1 < line.size() && line[i + 1] == '/')) return line.substr(0, i);
    }
    return line;
}

// Fields split at blanks or one comma; false (with `emptyField` set) on ",," or a leading comma.
class FieldSplitter {
public:
    explicit FieldSplitter(std::string_view line) noexcept : p_(line.data()), end_(line.data() + line.size()) {}

    bool next(std::string_view& field, bool& emptyField) noexcept {
        emptyField = false;
        skipBlanks();
        if (p_ == end_) return false;
        if (*p_ == ',') {
            if (first_) {
                emptyField = true;
                return false;
            }
            ++p_;
            skipBlanks();
            if (p_ == end_) return false;  // a trailing comma closes the line
            if (*p_ == ',') {
                emptyField = true;
                return false;
            }
        }
        first_ = false;
        const char* start = p_;
        while (p_ < end_ && !isBlank(*p_) && *p_ != ',') ++p_;
        field = {start, static_cast<std::size_t>(p_ - start)};
        return true;
    }

private:
    void skipBlanks() noexcept {
        while (p_ < end_ && isBlank(*p_)) ++p_;
    }
    const char* p_;
    const char* end_;
    bool first_ = true;
};

bool isColumnHeader(const std::array<std::string_view, 7>& fields, int n) {
    static constexpr std::array<std::string_view, 6> names{"x", "y", "z", "nx", "ny", "nz"};
    if (n != 3 && n != 6) return false;
    for (int i = 0; i < n; ++i) {
        const std::string_view f = fields[i];
        if (f.size() != names[i].size()) return false;
        for (std::size_t k = 0; k < f.size(); ++k) {
            if ((f[k] | 0x20) != names[i][k]) return false;
        }
    }
    return true;
}

}  // namespace

IndexedMesh readXyz(const std::filesystem::path& path) {
    const FileBytes bytes = readWholeFile(path);
    TextScanner scan(bytes.view(), path);
    std::vector<float> c[6];
    const std::size_t guess = bytes.size() / 24;  // a short line holds "x y z" in about 24 bytes
    for (int k = 0; k < 3; ++k) {
        c[k].reserve(guess);
        prefaultCapacity(c[k]);
    }

    int columns = 0;
    std::uint64_t firstDataLine = 0;
    std::string_view line;
    while (scan.nextLine(line)) {
        FieldSplitter split(withoutComment(line));
        std::array<std::string_view, 7> fields;
        int n = 0;
        bool emptyField = false;
        std::string_view field;
        while (n < 7 && split.next(field, emptyField)) fields[n++] = field;
        if (emptyField) scan.fail("an empty field between commas");
        if (n == 0) continue;
        if (n == 7) scan.fail("more than 6 numbers on a line, expected 3 (x y z) or 6 (x y z nx ny nz)");
        if (columns == 0 && firstDataLine == 0 && isColumnHeader(fields, n)) {
            firstDataLine = scan.lineNumber();  // the header line; data follows
            columns = n;
            if (n == 6) {
                for (int k = 3; k < 6; ++k) c[k].reserve(guess);
            }
            continue;
        }
        if (columns == 0) {
            if (n != 3 && n != 6) {
                scan.fail("expected 3 numbers (x y z) or 6 (x y z nx ny nz), found " + std::to_string(n) + " values");
            }
            columns = n;
            firstDataLine = scan.lineNumber();
            if (n == 6) {
                for (int k = 3; k < 6; ++k) c[k].reserve(guess);
            }
        } else if (n != columns) {
            scan.fail("expected " + std::to_string(columns) + " numbers per line, as line " +
                      std::to_string(firstDataLine) + " has, found " + std::to_string(n));
        }
        for (int k = 0; k < n; ++k) {
            float v;
            if (!parseFloat(fields[k], v)) scan.fail("expected a number, found " + quoteToken(fields[k]));
            if (!std::isfinite(v)) scan.fail("expected a finite number, found " + quoteToken(fields[k]));
            c[k].push_back(v);
        }
    }

    IndexedMesh mesh;
    PointCloud& cloud = mesh.vertices;
    if (columns == 6) cloud.enableNormals();  // on the empty cloud, then the arrays move in
    cloud.xs() = std::move(c[0]);
    cloud.ys() = std::move(c[1]);
    cloud.zs() = std::move(c[2]);
    if (columns == 6) {
        cloud.nxs() = std::move(c[3]);
        cloud.nys() = std::move(c[4]);
        cloud.nzs() = std::move(c[5]);
    }
    for (auto* v : {&cloud.xs(), &cloud.ys(), &cloud.zs(), &cloud.nxs(), &cloud.nys(), &cloud.nzs()}) v->shrink_to_fit();
    return mesh;
}

void writeXyz(const std::filesystem::path& path, const MeshView& mesh, const WriteOptions& options) {
    validateForWrite(mesh, options);
    std::string ext = path.extension().string();
    for (char& ch : ext) ch = static_cast<char>(ch >= 'A' && ch <= 'Z' ? ch + 32 : ch);
    const char sep = ext == ".csv" ? ',' : ' ';
    const PointCloud& v = mesh.vertices;
    const bool normals = options.writeNormals && v.hasNormals();
    AtomicFileWriter file(path, options.syncToDisk);
    TextOut out(file, options.precision);
    for (std::size_t i = 0; i < v.size(); ++i) {
        out.number(v.xs()[i]).put(sep).number(v.ys()[i]).put(sep).number(v.zs()[i]);
        if (normals) out.put(sep).number(v.nxs()[i]).put(sep).number(v.nys()[i]).put(sep).number(v.nzs()[i]);
        out.put('\n');
    }
    file.commit();
}

}  // namespace lithoscan::io
