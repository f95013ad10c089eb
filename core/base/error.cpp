#include "base/error.h"

#include <sstream>

namespace lithoscan {
namespace {

std::string describe(const std::filesystem::path& file, const FileLocation& where,
                     const std::string& message) {
    std::ostringstream text;
    text << file.string();
    if (where.line) {
        text << ':' << *where.line;
    } else if (where.byteOffset) {
        text << ": byte " << *where.byteOffset;
    }
    text << ": " << message;
    return text.str();
}

}  // namespace

IoError::IoError(std::filesystem::path file, FileLocation where, const std::string& message)
    : Error(describe(file, where, message)), file_(std::move(file)), where_(where), message_(message) {}

IoError::IoError(std::filesystem::path file, const std::string& message)
    : IoError(std::move(file), FileLocation{}, message) {}

}  // namespace lithoscan
