// The exception hierarchy of Lithoscan (DESIGN.md section 3).
// Everything the program throws on purpose derives from lithoscan::Error, so a caller can report
// any failure with what(); I/O errors also carry the file and the line or byte offset.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace lithoscan {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Where in a file something went wrong: a line for text formats, a byte offset for binary ones.
struct FileLocation {
    std::optional<std::uint64_t> line;
    std::optional<std::uint64_t> byteOffset;

    static FileLocation atLine(std::uint64_t l) { return {l, std::nullopt}; }
    static FileLocation atByte(std::uint64_t b) { return {std::nullopt, b}; }
};

// A file could not be opened, read, parsed or written. what() reads
// "<file>:<line>: <message>" or "<file>: byte <offset>: <message>".
class IoError : public Error {
public:
    IoError(std::filesystem::path file, FileLocation where, const std::string& message);
    IoError(std::filesystem::path file, const std::string& message);

    const std::filesystem::path& file() const noexcept { return file_; }
    const FileLocation& where() const noexcept { return where_; }
    const std::string& message() const noexcept { return message_; }

private:
    std::filesystem::path file_;
    FileLocation where_;
    std::string message_;
};

// An argument or option outside what an algorithm accepts.
class InvalidArgument : public Error {
public:
    using Error::Error;
};

// Work stopped because the caller asked for it through Progress (see progress.h).
class Cancelled : public Error {
public:
    Cancelled() : Error("cancelled") {}
};

}  // namespace lithoscan
