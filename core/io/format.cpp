// Formats by file extension (mesh_io.h).
#include <algorithm>
#include <array>
#include <string>

#include "io/mesh_io.h"

#include "base/error.h"

namespace lithoscan {
namespace {

constexpr std::array<std::string_view, 1> kPly{".ply"};
constexpr std::array<std::string_view, 3> kXyz{".xyz", ".txt", ".csv"};
constexpr std::array<std::string_view, 1> kOff{".off"};
constexpr std::array<std::string_view, 1> kObj{".obj"};
constexpr std::array<std::string_view, 1> kStl{".stl"};
constexpr std::array<std::string_view, 1> kPcd{".pcd"};
constexpr std::array<std::string_view, 1> kOm{".om"};
constexpr std::array kAll{FileFormat::Ply, FileFormat::Xyz, FileFormat::Off, FileFormat::Obj,
                          FileFormat::Stl, FileFormat::Pcd, FileFormat::Om};

std::string lowered(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c); });
    return out;
}

}  // namespace

std::span<const std::string_view> formatExtensions(FileFormat f) noexcept {
    switch (f) {
        case FileFormat::Ply: return kPly;
        case FileFormat::Xyz: return kXyz;
        case FileFormat::Off: return kOff;
        case FileFormat::Obj: return kObj;
        case FileFormat::Stl: return kStl;
        case FileFormat::Pcd: return kPcd;
        case FileFormat::Om: return kOm;
    }
    return {};
}

std::optional<FileFormat> formatFromExtension(std::string_view extension) noexcept {
    if (extension.empty() || extension.size() > 8) return std::nullopt;
    char buffer[10] = {'.'};
    std::size_t n = 1;
    for (char c : extension.front() == '.' ? extension.substr(1) : extension) {
        buffer[n++] = static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c);
    }
    const std::string_view ext(buffer, n);
    for (FileFormat f : kAll) {
        for (std::string_view e : formatExtensions(f)) {
            if (e == ext) return f;
        }
    }
    return std::nullopt;
}

FileFormat formatFromPath(const std::filesystem::path& path) {
    const std::string ext = path.extension().string();
    if (const auto f = formatFromExtension(ext)) return *f;
    std::string known;
    for (FileFormat f : kAll) {
        for (std::string_view e : formatExtensions(f)) known += (known.empty() ? "" : ", ") + std::string(e);
    }
    throw IoError(path, ext.empty() ? "the file name has no extension to tell its format; expected one of " + known
                                    : "unknown file extension '" + lowered(ext) + "'; expected one of " + known);
}

const char* formatName(FileFormat f) noexcept {
    switch (f) {
        case FileFormat::Ply: return "PLY";
        case FileFormat::Xyz: return "XYZ";
        case FileFormat::Off: return "OFF";
        case FileFormat::Obj: return "OBJ";
        case FileFormat::Stl: return "STL";
        case FileFormat::Pcd: return "PCD";
        case FileFormat::Om: return "OM";
    }
    return "?";
}

bool formatHoldsFaces(FileFormat f) noexcept {
    return f == FileFormat::Ply || f == FileFormat::Off || f == FileFormat::Obj || f == FileFormat::Stl ||
           f == FileFormat::Om;
}

}  // namespace lithoscan
