// A Transport over a POSIX file descriptor: ptys and ttys via termios (raw mode, the line
// settings applied where the device has them), poll(2) for every wait. Also used by the
// libserialport transport for its I/O (serialport_transport.cpp), which is why it is a class
// of its own rather than hidden in transport.cpp. Internal to core/acquisition.
#pragma once

#include <string>

#include "acquisition/transport.h"

namespace lithoscan::acq::detail {

// I/O on an open, non-blocking descriptor, shared by both transports.
IoResult pollRead(int fd, std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout);
IoResult pollWrite(int fd, std::span<const std::uint8_t> data, std::chrono::milliseconds timeout);

// Applies raw mode and `settings` to a tty; returns an empty string or the reason it failed.
std::string configureTty(int fd, const SerialSettings& settings);

OpenResult openPosix(const std::string& path, const SerialSettings& settings);
OpenResult openSerialport(const std::string& path, const SerialSettings& settings);

}  // namespace lithoscan::acq::detail
