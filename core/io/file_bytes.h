// The whole content of a file in memory. The readers parse from one buffer because that is
// what lets every count in a header be checked against the bytes really there before anything
// is allocated, and because it is fast: a regular file is mapped (mmap), not copied. Measured
// on the development VM, copying a 240 MB file into fresh heap memory took 1.0 s, most of it
// first-touch page faults, while mapping the cached file and walking it took 0.11 s.
//
// A mapped file that another program truncates while it is being read would fault (SIGBUS);
// Lithoscan itself never truncates in place (AtomicFileWriter replaces files by rename).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string_view>

namespace lithoscan::io {

class FileBytes {
public:
    FileBytes() = default;
    ~FileBytes();
    FileBytes(FileBytes&& other) noexcept;
    FileBytes& operator=(FileBytes&& other) noexcept;
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;

    const char* data() const noexcept { return data_; }
    std::size_t size() const noexcept { return size_; }
    std::string_view view() const noexcept { return {data_, size_}; }

private:
    friend FileBytes readWholeFile(const std::filesystem::path& path);
    void release() noexcept;

    char* data_ = nullptr;
    std::size_t size_ = 0;
    bool mapped_ = false;  // mmap'ed, else allocated with new[]
};

// Reads (maps) the file completely; IoError naming the file and the reason if it cannot be
// opened or read, or is a directory. Pipes and other non-regular files are read to their end.
FileBytes readWholeFile(const std::filesystem::path& path);

}  // namespace lithoscan::io
