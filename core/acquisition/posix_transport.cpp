#include "acquisition/posix_transport.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

namespace lithoscan::acq::detail {
namespace {

using Clock = std::chrono::steady_clock;

int remainingMs(Clock::time_point deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    return left <= 0 ? 0 : static_cast<int>(std::min<long long>(left, 1 << 30));
}

bool isHangupErrno(int e) { return e == EIO || e == ENXIO || e == ENODEV || e == EPIPE || e == EBADF; }

speed_t speedFor(int baud) {
    switch (baud) {
        case 1200: return B1200;
        case 2400: return B2400;
        case 4800: return B4800;
        case 9600: return B9600;
        case 19200: return B19200;
        case 38400: return B38400;
        case 57600: return B57600;
        case 115200: return B115200;
        case 230400: return B230400;
        case 460800: return B460800;
        case 921600: return B921600;
        case 1000000: return B1000000;
        case 2000000: return B2000000;
        default: return 0;
    }
}

class PosixTransport final : public Transport {
public:
    PosixTransport(int fd, std::string path, bool tty) : fd_(fd), path_(std::move(path)), tty_(tty) {}
    ~PosixTransport() override { close(); }

    IoResult read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
        if (fd_ < 0) return {IoStatus::Disconnected, 0, path_ + ": not open"};
        return pollRead(fd_, buffer, timeout);
    }
    IoResult write(std::span<const std::uint8_t> data, std::chrono::milliseconds timeout) override {
        if (fd_ < 0) return {IoStatus::Disconnected, 0, path_ + ": not open"};
        return pollWrite(fd_, data, timeout);
    }
    void close() override {
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
    }
    bool isOpen() const override { return fd_ >= 0; }
    std::string description() const override { return path_ + (tty_ ? " (POSIX tty)" : " (POSIX file)"); }
    void discardInput() override {
        if (fd_ >= 0 && tty_) ::tcflush(fd_, TCIFLUSH);
    }

private:
    int fd_;
    std::string path_;
    bool tty_;
};

}  // namespace

IoResult pollRead(int fd, std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
        pollfd p{fd, POLLIN, 0};
        const int r = ::poll(&p, 1, remainingMs(deadline));
        if (r < 0) {
            if (errno == EINTR) continue;
            return {IoStatus::Failed, 0, std::string("poll: ") + std::strerror(errno)};
        }
        if (r == 0) return {IoStatus::Timeout, 0, {}};
        if (p.revents & POLLNVAL) return {IoStatus::Disconnected, 0, "the port was closed"};
        // Data first: a peer that wrote and hung up leaves both POLLIN and POLLHUP.
        const ssize_t n = ::read(fd, buffer.data(), buffer.size());
        if (n > 0) return {IoStatus::Ok, static_cast<std::size_t>(n), {}};
        if (n == 0) return {IoStatus::Disconnected, 0, "the other end hung up"};
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) {
            if (p.revents & (POLLHUP | POLLERR)) return {IoStatus::Disconnected, 0, "the other end hung up"};
            if (remainingMs(deadline) == 0) return {IoStatus::Timeout, 0, {}};
            continue;
        }
        if (isHangupErrno(errno)) return {IoStatus::Disconnected, 0, std::string("the device went away (") + std::strerror(errno) + ")"};
        return {IoStatus::Failed, 0, std::string("read: ") + std::strerror(errno)};
    }
}

IoResult pollWrite(int fd, std::span<const std::uint8_t> data, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    std::size_t done = 0;
    while (done < data.size()) {
        const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
            if (isHangupErrno(errno)) return {IoStatus::Disconnected, done, std::string("the device went away (") + std::strerror(errno) + ")"};
            return {IoStatus::Failed, done, std::string("write: ") + std::strerror(errno)};
        }
        pollfd p{fd, POLLOUT, 0};
        const int r = ::poll(&p, 1, remainingMs(deadline));
        if (r < 0 && errno != EINTR) return {IoStatus::Failed, done, std::string("poll: ") + std::strerror(errno)};
        if (r == 0) return {IoStatus::Timeout, done, {}};
        if (r > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) && !(p.revents & POLLOUT))
            return {IoStatus::Disconnected, done, "the other end hung up"};
    }
    return {IoStatus::Ok, done, {}};
}

std::string configureTty(int fd, const SerialSettings& s) {
    termios t{};
    if (::tcgetattr(fd, &t) != 0) return std::string("tcgetattr: ") + std::strerror(errno);
    ::cfmakeraw(&t);
    const speed_t sp = speedFor(s.baudRate);
    if (sp == 0) return "unsupported baud rate " + std::to_string(s.baudRate);
    ::cfsetispeed(&t, sp);
    ::cfsetospeed(&t, sp);
    t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS);
    switch (s.dataBits) {
        case 5: t.c_cflag |= CS5; break;
        case 6: t.c_cflag |= CS6; break;
        case 7: t.c_cflag |= CS7; break;
        case 8: t.c_cflag |= CS8; break;
        default: return "unsupported data bits " + std::to_string(s.dataBits);
    }
    if (s.parity != Parity::None) t.c_cflag |= PARENB | (s.parity == Parity::Odd ? PARODD : 0);
    if (s.stopBits == 2) t.c_cflag |= CSTOPB;
    if (s.flowControl == FlowControl::RtsCts) t.c_cflag |= CRTSCTS;
    if (s.flowControl == FlowControl::XonXoff) t.c_iflag |= IXON | IXOFF;
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (::tcsetattr(fd, TCSANOW, &t) != 0) return std::string("tcsetattr: ") + std::strerror(errno);
    return {};
}

OpenResult openPosix(const std::string& path, const SerialSettings& settings) {
    const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return OpenError{path + ": " + std::strerror(errno)};
    const bool tty = ::isatty(fd) == 1;
    if (tty) {
        const std::string why = configureTty(fd, settings);
        if (!why.empty()) {
            ::close(fd);
            return OpenError{path + ": " + why};
        }
        ::tcflush(fd, TCIOFLUSH);
    }
    return std::unique_ptr<Transport>(new PosixTransport(fd, path, tty));
}

}  // namespace lithoscan::acq::detail
