// Byte transports to the gantry's two serial links (DESIGN.md sections 4 and 5). Two
// implementations behind one interface: libserialport for real serial ports (listing with
// descriptions, opening, line settings) and POSIX termios/poll for pseudo-terminals and other
// paths libserialport 0.1.1 refuses (it cannot open a Linux pty, and it reports a hang-up as a
// timeout). Both do their I/O with poll(2) on the port's descriptor, so a hang-up is seen
// (POLLHUP, EIO, or a 0-byte read after a wake-up) and reported as Disconnected.
//
// Nothing here blocks longer than the timeout it is given. Failures on the line are values
// (IoResult), not exceptions: a disconnect is an expected event of a scan session.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace lithoscan::acq {

enum class Parity : std::uint8_t { None, Odd, Even };
enum class FlowControl : std::uint8_t { None, RtsCts, XonXoff };

struct SerialSettings {
    int baudRate = 115200;   // both gantry links run 115200 8N1 (DESIGN.md section 5)
    int dataBits = 8;
    Parity parity = Parity::None;
    int stopBits = 1;
    FlowControl flowControl = FlowControl::None;
};

enum class IoStatus : std::uint8_t {
    Ok,            // `bytes` transferred (for read: at least one)
    Timeout,       // nothing arrived / could be written within the timeout
    Disconnected,  // the other end hung up or the device went away: reopen with back-off
    Failed,        // another error (message says which); the transport stays open
};

struct IoResult {
    IoStatus status = IoStatus::Ok;
    std::size_t bytes = 0;
    std::string message;  // for Disconnected and Failed
    bool ok() const noexcept { return status == IoStatus::Ok; }
};

class Transport {
public:
    virtual ~Transport() = default;
    // Waits up to `timeout` for data and returns what is there (at least one byte when Ok).
    virtual IoResult read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) = 0;
    // Writes all of `data` unless `timeout` passes first (then `bytes` says how much went).
    virtual IoResult write(std::span<const std::uint8_t> data, std::chrono::milliseconds timeout) = 0;
    virtual void close() = 0;
    virtual bool isOpen() const = 0;
    // The path it was opened with and the implementation, e.g. "/tmp/motion (POSIX tty)".
    virtual std::string description() const = 0;
    // Discards bytes received but not read (after a reset).
    virtual void discardInput() = 0;

    IoResult write(std::string_view text, std::chrono::milliseconds timeout) {
        return write(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), timeout);
    }
};

struct OpenError {
    std::string message;  // names the path and the reason, e.g. "/dev/ttyUSB0: permission denied"
};
using OpenResult = std::variant<std::unique_ptr<Transport>, OpenError>;

enum class TransportKind : std::uint8_t { Auto, Posix, Serialport };

// Opens `path` with `settings`. Auto: ptys (and symlinks to them), FIFOs and other paths that
// libserialport does not list go through POSIX termios; real ports through libserialport,
// falling back to POSIX when libserialport refuses a device that POSIX can open.
OpenResult openTransport(const std::string& path, const SerialSettings& settings = {},
                         TransportKind kind = TransportKind::Auto);

struct PortInfo {
    std::string path;         // e.g. /dev/ttyACM0
    std::string description;  // e.g. "Arduino Uno (USB 2341:0043, serial 8573...)"
    std::string transport;    // "usb", "native", "bluetooth"
};
// The serial ports libserialport finds (ptys are not listed: they have no sysfs entry).
// Throws Error when the system's port list cannot be read.
std::vector<PortInfo> listSerialPorts();

// Exponential back-off for reconnecting: 100 ms, 200 ms, ... capped at `maxDelay`.
class Backoff {
public:
    explicit Backoff(std::chrono::milliseconds first = std::chrono::milliseconds(100),
                     std::chrono::milliseconds maxDelay = std::chrono::milliseconds(2000))
        : first_(first), max_(maxDelay), next_(first) {}
    std::chrono::milliseconds next() {
        const auto d = next_;
        next_ = std::min(max_, next_ * 2);
        ++attempts_;
        return d;
    }
    void reset() {
        next_ = first_;
        attempts_ = 0;
    }
    int attempts() const noexcept { return attempts_; }

private:
    std::chrono::milliseconds first_, max_, next_;
    int attempts_ = 0;
};

}  // namespace lithoscan::acq
