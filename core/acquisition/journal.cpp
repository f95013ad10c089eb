#include "acquisition/journal.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <unistd.h>

#include "acquisition/byte_buffer.h"
#include "acquisition/crc32.h"
#include "base/error.h"

namespace lithoscan::acq {
namespace {

constexpr char kMagic[8] = {'L', 'S', 'J', 'O', 'U', 'R', 'N', '1'};
constexpr std::uint32_t kMaxRecord = 1u << 20;

std::string sysError(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

}  // namespace

JournalReadResult readJournal(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw IoError(path, sysError("cannot open the journal"));
    std::vector<std::uint8_t> data;
    std::uint8_t buf[1 << 16];
    for (;;) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            ::close(fd);
            throw IoError(path, sysError("cannot read the journal"));
        }
        if (n == 0) break;
        data.insert(data.end(), buf, buf + n);
    }
    ::close(fd);
    JournalReadResult r;
    if (data.size() < sizeof kMagic) {
        if (!data.empty() && std::memcmp(data.data(), kMagic, data.size()) != 0)
            throw IoError(path, FileLocation::atByte(0), "not a Lithoscan scan journal");
        r.discardedBytes = data.size();  // a header torn by a crash right after creation
        return r;
    }
    if (std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
        throw IoError(path, FileLocation::atByte(0), "not a Lithoscan scan journal");
    std::size_t pos = sizeof kMagic;
    while (data.size() - pos >= 9) {
        ByteReader rd(std::span<const std::uint8_t>(data).subspan(pos));
        const auto len = rd.get<std::uint32_t>();
        if (len > kMaxRecord || data.size() - pos < 9 + std::size_t{len}) break;
        const auto body = std::span(data).subspan(pos + 4, 1 + std::size_t{len});
        std::uint32_t crc;
        std::memcpy(&crc, data.data() + pos + 5 + len, 4);
        if (crc != crc32(body)) break;
        const auto type = body[0];
        if (type < 1 || type > 4) break;
        r.entries.push_back({static_cast<JournalRecord>(type), std::vector<std::uint8_t>(body.begin() + 1, body.end())});
        pos += 9 + len;
    }
    r.validBytes = pos;
    r.discardedBytes = data.size() - pos;
    return r;
}

JournalWriter::JournalWriter(const std::filesystem::path& path, bool fresh, std::chrono::milliseconds syncInterval)
    : path_(path), interval_(syncInterval), lastSync_(std::chrono::steady_clock::now()) {
    std::error_code ec;
    if (!fresh && std::filesystem::exists(path, ec)) {
        const auto r = readJournal(path);
        fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
        if (fd_ < 0) throw IoError(path, sysError("cannot open the journal for writing"));
        if (r.validBytes == 0) {
            if (::ftruncate(fd_, 0) != 0) throw IoError(path, sysError("cannot truncate the journal"));
            if (::write(fd_, kMagic, sizeof kMagic) != static_cast<ssize_t>(sizeof kMagic)) throw IoError(path, sysError("cannot write"));
            size_ = sizeof kMagic;
        } else {
            if (::ftruncate(fd_, static_cast<off_t>(r.validBytes)) != 0) throw IoError(path, sysError("cannot truncate the journal's torn tail"));
            size_ = r.validBytes;
        }
        truncated_ = r.discardedBytes;
        if (::lseek(fd_, static_cast<off_t>(size_), SEEK_SET) < 0) throw IoError(path, sysError("cannot seek"));
        ::fdatasync(fd_);
        return;
    }
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) throw IoError(path, sysError("cannot create the journal"));
    if (::write(fd_, kMagic, sizeof kMagic) != static_cast<ssize_t>(sizeof kMagic)) throw IoError(path, sysError("cannot write"));
    size_ = sizeof kMagic;
    ::fsync(fd_);
    // The new file's name must survive a power cut too: sync the folder.
    const int dir = ::open(path.parent_path().empty() ? "." : path.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
        ::fsync(dir);
        ::close(dir);
    }
}

JournalWriter::~JournalWriter() {
    if (fd_ >= 0) {
        ::fdatasync(fd_);
        ::close(fd_);
    }
}

void JournalWriter::append(JournalRecord type, std::span<const std::uint8_t> payload) {
    if (payload.size() > kMaxRecord) throw InvalidArgument("journal record too large");
    buf_.clear();
    ByteWriter w(buf_);
    w.put(static_cast<std::uint32_t>(payload.size())).put(static_cast<std::uint8_t>(type)).putBytes(payload);
    w.put(crc32(std::span(buf_).subspan(4)));
    std::size_t done = 0;
    while (done < buf_.size()) {
        const ssize_t n = ::write(fd_, buf_.data() + done, buf_.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw IoError(path_, FileLocation::atByte(size_ + done), sysError("cannot append to the journal"));
        done += static_cast<std::size_t>(n);
    }
    size_ += buf_.size();
    const auto now = std::chrono::steady_clock::now();
    if (now - lastSync_ >= interval_) sync();
}

void JournalWriter::sync() {
    if (::fdatasync(fd_) != 0) throw IoError(path_, sysError("cannot flush the journal to the disk"));
    lastSync_ = std::chrono::steady_clock::now();
}

}  // namespace lithoscan::acq
