// The master side of a pseudo-terminal, for the gantry simulator and the tests: opened with
// posix_openpt/grantpt/unlockpt, raw mode, non-blocking, optionally published under a symlink.
// A read on the master returns EIO while no client has the slave open ("no client": wait,
// do not spin; see waitForClient).
#pragma once

#include <chrono>
#include <filesystem>
#include <span>
#include <string>

#include "acquisition/transport.h"

namespace lithoscan::acq {

class PtyMaster {
public:
    // Throws Error when no pty can be made or the symlink cannot be placed.
    explicit PtyMaster(std::filesystem::path link = {});
    ~PtyMaster();
    PtyMaster(const PtyMaster&) = delete;
    PtyMaster& operator=(const PtyMaster&) = delete;

    const std::string& slavePath() const noexcept { return slave_; }
    const std::filesystem::path& link() const noexcept { return link_; }
    int fd() const noexcept { return fd_; }

    // Ok with data; Timeout; Disconnected while no client holds the slave open (EIO), after
    // sleeping out the timeout in short steps so that a caller's loop does not spin.
    IoResult read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout);
    IoResult write(std::span<const std::uint8_t> data, std::chrono::milliseconds timeout);

    // Hangs up on the client (closes this master: the client reads EIO/POLLHUP) and opens a
    // fresh pty under the same symlink, which a client can then reopen.
    void hangUpAndReopen();

private:
    void open();
    int fd_ = -1;
    std::string slave_;
    std::filesystem::path link_;
};

}  // namespace lithoscan::acq
