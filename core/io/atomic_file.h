// Writing a file so that the target is either the old content or the complete new one, never a
// half-written file: the data goes to a temporary file in the target's folder (same file system,
// so the final rename(2) is atomic, POSIX.1-2017 rename()), which replaces the target only when
// every byte is written and, by default, flushed to the disk. On any failure the temporary file
// is removed and IoError names the target; an existing target is left untouched.
//
// A target that exists and is not a regular file (a device such as /dev/null, a pipe) cannot be
// replaced by rename; it is written in place.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string_view>

namespace lithoscan::io {

class AtomicFileWriter {
public:
    static constexpr std::size_t kBufferSize = std::size_t{4} << 20;

    // Creates the temporary file; IoError if the folder is missing or not writable.
    // syncToDisk: fsync the data before the rename and the folder after it, so that a power
    // loss cannot leave an empty or partial file under the target's name.
    explicit AtomicFileWriter(const std::filesystem::path& target, bool syncToDisk = true);
    ~AtomicFileWriter();  // without a successful commit(): removes the temporary file
    AtomicFileWriter(const AtomicFileWriter&) = delete;
    AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

    void write(const void* data, std::size_t size);
    void write(std::string_view text) { write(text.data(), text.size()); }

    // Direct access to the buffer for formatting in place: room for `size` (<= kBufferSize)
    // bytes, then advance() by the number actually written.
    char* reserve(std::size_t size);
    void advance(std::size_t size) noexcept { used_ += size; }

    // Writes what is buffered, syncs, and renames the temporary file over the target.
    void commit();

    const std::filesystem::path& target() const noexcept { return target_; }
    std::uint64_t bytesWritten() const noexcept { return flushed_ + used_; }

private:
    void flush();
    void writeOut(const char* data, std::size_t size);
    [[noreturn]] void fail(const std::string& what, int err);
    void discard() noexcept;

    std::filesystem::path target_;     // as given, for messages
    std::filesystem::path finalPath_;  // target with a symbolic link resolved
    std::filesystem::path tempPath_;   // empty when writing in place
    int fd_ = -1;
    bool sync_ = true;
    bool committed_ = false;
    std::unique_ptr<char[]> buffer_;
    std::size_t used_ = 0;
    std::uint64_t flushed_ = 0;
};

}  // namespace lithoscan::io
