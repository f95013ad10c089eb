#include "io/file_bytes.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>
#include <string>
#include <utility>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/error.h"

namespace lithoscan::io {
namespace {

// Closes the descriptor on every path out of readWholeFile.
struct Descriptor {
    int fd = -1;
    ~Descriptor() {
        if (fd >= 0) ::close(fd);
    }
};

[[noreturn]] void failErrno(const std::filesystem::path& path, const char* what, int err) {
    throw IoError(path, std::string(what) + ": " + std::strerror(err));
}

}  // namespace

FileBytes::~FileBytes() { release(); }

FileBytes::FileBytes(FileBytes&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)), mapped_(other.mapped_) {}

FileBytes& FileBytes::operator=(FileBytes&& other) noexcept {
    if (this != &other) {
        release();
        data_ = std::exchange(other.data_, nullptr);
        size_ = std::exchange(other.size_, 0);
        mapped_ = other.mapped_;
    }
    return *this;
}

void FileBytes::release() noexcept {
    if (data_ && mapped_) ::munmap(data_, size_);
    else delete[] data_;
    data_ = nullptr;
    size_ = 0;
}

FileBytes readWholeFile(const std::filesystem::path& path) {
    Descriptor file;
    do {
        file.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    } while (file.fd < 0 && errno == EINTR);
    if (file.fd < 0) failErrno(path, "cannot open for reading", errno);

    struct stat st {};
    if (::fstat(file.fd, &st) != 0) failErrno(path, "cannot query the file", errno);
    if (S_ISDIR(st.st_mode)) throw IoError(path, "is a directory, expected a file");

    FileBytes bytes;
    if (S_ISREG(st.st_mode)) {
        if (st.st_size == 0) return bytes;
        const auto size = static_cast<std::size_t>(st.st_size);
        // MAP_POPULATE reads the whole file ahead in large requests instead of page by page.
        void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, file.fd, 0);
        if (p != MAP_FAILED) {
            (void)::madvise(p, size, MADV_SEQUENTIAL);
            bytes.data_ = static_cast<char*>(p);
            bytes.size_ = size;
            bytes.mapped_ = true;
            return bytes;
        }
        // Some file systems (FUSE mounts, for one) cannot map: read instead.
    }

    std::size_t capacity = S_ISREG(st.st_mode) ? static_cast<std::size_t>(st.st_size) + 1 : std::size_t{1} << 16;
    std::unique_ptr<char[]> data(new char[capacity]);
    std::size_t size = 0;
    for (;;) {
        if (size == capacity) {
            const std::size_t grown = capacity * 2;
            std::unique_ptr<char[]> bigger(new char[grown]);
            std::memcpy(bigger.get(), data.get(), size);
            data = std::move(bigger);
            capacity = grown;
        }
        // Linux transfers at most about 2 GiB per read(); the loop covers larger files.
        const std::size_t want = std::min<std::size_t>(capacity - size, std::size_t{1} << 30);
        const ssize_t n = ::read(file.fd, data.get() + size, want);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) failErrno(path, "cannot read", errno);
        if (n == 0) break;
        size += static_cast<std::size_t>(n);
    }
    bytes.data_ = data.release();
    bytes.size_ = size;
    bytes.mapped_ = false;
    return bytes;
}

}  // namespace lithoscan::io
