#include "acquisition/pty.h"

#include <cerrno>
#include <cstring>
#include <thread>

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include "acquisition/posix_transport.h"
#include "base/error.h"

namespace lithoscan::acq {

PtyMaster::PtyMaster(std::filesystem::path link) : link_(std::move(link)) { open(); }

PtyMaster::~PtyMaster() {
    if (fd_ >= 0) ::close(fd_);
    if (!link_.empty()) {
        std::error_code ec;
        if (std::filesystem::is_symlink(link_, ec)) std::filesystem::remove(link_, ec);
    }
}

void PtyMaster::open() {
    const int fd = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (fd < 0) throw Error(std::string("cannot open a pseudo-terminal: ") + std::strerror(errno));
    if (::grantpt(fd) != 0 || ::unlockpt(fd) != 0) {
        ::close(fd);
        throw Error(std::string("cannot unlock a pseudo-terminal: ") + std::strerror(errno));
    }
    char name[128];
    if (::ptsname_r(fd, name, sizeof name) != 0) {
        ::close(fd);
        throw Error("cannot name a pseudo-terminal");
    }
    // Raw mode on the master side too, so that nothing is echoed or translated.
    termios t{};
    if (::tcgetattr(fd, &t) == 0) {
        ::cfmakeraw(&t);
        ::tcsetattr(fd, TCSANOW, &t);
    }
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    ::fcntl(fd, F_SETFD, FD_CLOEXEC);
    fd_ = fd;
    slave_ = name;
    if (!link_.empty()) {
        std::error_code ec;
        const auto tmp = link_.string() + ".tmp-link";
        std::filesystem::remove(tmp, ec);
        std::filesystem::create_symlink(slave_, tmp, ec);
        if (!ec) std::filesystem::rename(tmp, link_, ec);  // atomic replacement of an old link
        if (ec) throw Error("cannot make the symlink " + link_.string() + " to " + slave_ + ": " + ec.message());
    }
}

IoResult PtyMaster::read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + timeout;
    for (;;) {
        IoResult r = detail::pollRead(fd_, buffer, std::chrono::duration_cast<std::chrono::milliseconds>(
                                                         std::max(Clock::duration::zero(), deadline - Clock::now())));
        if (r.status != IoStatus::Disconnected) return r;
        // No client: the master polls as hung up at once. Sleep instead of spinning.
        const auto left = deadline - Clock::now();
        if (left <= Clock::duration::zero()) return r;
        std::this_thread::sleep_for(std::min<Clock::duration>(left, std::chrono::milliseconds(20)));
        if (Clock::now() >= deadline) return r;
    }
}

IoResult PtyMaster::write(std::span<const std::uint8_t> data, std::chrono::milliseconds timeout) {
    return detail::pollWrite(fd_, data, timeout);
}

void PtyMaster::hangUpAndReopen() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    open();
}

}  // namespace lithoscan::acq
