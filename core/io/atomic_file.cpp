#include "io/atomic_file.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/error.h"
#include "io/memory_hint.h"

namespace lithoscan::io {
namespace {

// A name no other writer (thread or process) picks: pid, a process-wide counter and a random
// word. Hidden (leading dot) so that file browsers do not show it while it is being written.
std::string temporaryName(const std::filesystem::path& target) {
    static std::atomic<std::uint64_t> counter{0};
    static const std::uint64_t salt = [] {
        std::random_device rd;
        return (std::uint64_t{rd()} << 32) ^ rd();
    }();
    char suffix[64];
    std::snprintf(suffix, sizeof suffix, ".tmp-%ld-%llx", static_cast<long>(::getpid()),
                  static_cast<unsigned long long>(salt ^ (counter.fetch_add(1) * 0x9E3779B97F4A7C15ull)));
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict, PR 105329) about "." + string.
    // A name near NAME_MAX (255 bytes) is shortened so that the suffix still fits.
    std::string name(1, '.');
    name += target.filename().string().substr(0, 200);
    name += suffix;
    return name;
}

bool syncDirectory(const std::filesystem::path& dir) {
    const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return false;
    const bool ok = ::fsync(fd) == 0 || errno == EINVAL;  // some file systems cannot sync folders
    ::close(fd);
    return ok;
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(const std::filesystem::path& target, bool syncToDisk)
    : target_(target), finalPath_(target), sync_(syncToDisk), buffer_(new char[kBufferSize]) {
    if (target.empty() || !target.has_filename()) throw IoError(target, "expected a file name to write");
    prefault(buffer_.get(), kBufferSize);

    std::error_code ec;
    // Writing through a symbolic link replaces the file it points to, not the link.
    if (std::filesystem::is_symlink(target, ec)) {
        const auto resolved = std::filesystem::weakly_canonical(target, ec);
        if (!ec) finalPath_ = resolved;
    }
    struct stat st {};
    const bool exists = ::stat(finalPath_.c_str(), &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) throw IoError(target, "is a directory, expected a file to write");

    if (exists && !S_ISREG(st.st_mode)) {
        do {
            fd_ = ::open(finalPath_.c_str(), O_WRONLY | O_CLOEXEC);
        } while (fd_ < 0 && errno == EINTR);
        if (fd_ < 0) fail("cannot open for writing", errno);
        return;
    }

    const std::filesystem::path dir = finalPath_.parent_path();
    for (int attempt = 0; attempt < 16 && fd_ < 0; ++attempt) {
        tempPath_ = dir / temporaryName(finalPath_);
        fd_ = ::open(tempPath_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd_ < 0 && errno != EEXIST && errno != EINTR) {
            const int err = errno;
            tempPath_.clear();
            std::string where = "cannot create a file in ";
            where += dir.empty() ? std::string("the current folder") : dir.string();
            fail(where, err);
        }
    }
    if (fd_ < 0) {
        tempPath_.clear();
        fail("cannot create a temporary file", EEXIST);
    }
    // A replaced file keeps its permission bits; a new one gets 0666 less the umask from open().
    if (exists) (void)::fchmod(fd_, st.st_mode & 07777);
}

AtomicFileWriter::~AtomicFileWriter() { discard(); }

void AtomicFileWriter::discard() noexcept {
    if (fd_ >= 0) {
        ::close(fd_);
        fd_ = -1;
    }
    if (!committed_ && !tempPath_.empty()) {
        ::unlink(tempPath_.c_str());
        tempPath_.clear();
    }
}

void AtomicFileWriter::fail(const std::string& what, int err) {
    const std::string message = what + ": " + std::strerror(err);
    discard();
    throw IoError(target_, message);
}

void AtomicFileWriter::writeOut(const char* data, std::size_t size) {
    if (fd_ < 0) throw IoError(target_, "write after the file was closed");
    while (size > 0) {
        const ssize_t n = ::write(fd_, data, std::min<std::size_t>(size, std::size_t{1} << 30));
        if (n < 0) {
            if (errno == EINTR) continue;
            fail("cannot write after " + std::to_string(flushed_) + " bytes", errno);
        }
        if (n == 0) fail("cannot write after " + std::to_string(flushed_) + " bytes", EIO);
        data += n;
        size -= static_cast<std::size_t>(n);
        flushed_ += static_cast<std::uint64_t>(n);
    }
}

void AtomicFileWriter::flush() {
    if (used_ == 0) return;
    const std::size_t n = used_;
    used_ = 0;
    writeOut(buffer_.get(), n);
}

void AtomicFileWriter::write(const void* data, std::size_t size) {
    const char* bytes = static_cast<const char*>(data);
    if (used_ + size <= kBufferSize) {
        std::memcpy(buffer_.get() + used_, bytes, size);
        used_ += size;
        return;
    }
    flush();
    if (size >= kBufferSize / 2) {
        writeOut(bytes, size);  // large blocks skip the copy
    } else {
        std::memcpy(buffer_.get(), bytes, size);
        used_ = size;
    }
}

char* AtomicFileWriter::reserve(std::size_t size) {
    if (size > kBufferSize) throw IoError(target_, "internal: reserve() larger than the write buffer");
    if (used_ + size > kBufferSize) flush();
    return buffer_.get() + used_;
}

void AtomicFileWriter::commit() {
    if (committed_) return;
    flush();
    if (tempPath_.empty()) {  // written in place
        const int fd = fd_;
        fd_ = -1;
        if (::close(fd) != 0 && errno != EINTR) fail("cannot finish writing", errno);
        committed_ = true;
        return;
    }
    if (sync_ && ::fdatasync(fd_) != 0 && errno != EINVAL) fail("cannot flush to the disk", errno);
    // close() reports deferred write errors on some file systems (NFS, quotas).
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0 && errno != EINTR) fail("cannot finish writing", errno);
    if (::rename(tempPath_.c_str(), finalPath_.c_str()) != 0) fail("cannot replace the file", errno);
    committed_ = true;
    tempPath_.clear();
    // The rename itself is durable only once the folder is synced; the data already is, so a
    // failure here is not worth failing the write for.
    if (sync_) (void)syncDirectory(finalPath_.parent_path());
}

}  // namespace lithoscan::io
