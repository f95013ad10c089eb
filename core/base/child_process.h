// A program run as a child process with its output in a log file, stopped (SIGTERM, then
// SIGKILL after two seconds) when the object goes away: how `lithoscan-cli demo` and the
// end-to-end tests run lithoscan-gantry-sim beside themselves.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <sys/types.h>

namespace lithoscan {

class ChildProcess {
public:
    // argv[0] is the program's path. Throws Error when it cannot be started (fork fails); a
    // program that cannot be executed exits at once with code 127.
    ChildProcess(std::vector<std::string> argv, const std::filesystem::path& log);
    ~ChildProcess();
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    bool exited();            // has it ended (reaped then)
    std::string log() const;  // what it has written so far
    // Waits up to `seconds` until the log holds `text`; false when it did not, or the child ended.
    bool waitForLog(const std::string& text, double seconds);

private:
    std::filesystem::path log_;
    pid_t pid_ = -1;
};

}  // namespace lithoscan
