// Starts lithoscan-gantry-sim for an e2e test and stops it afterwards (SIGTERM to its pid).
#pragma once

#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "e2e/run_command.h"

namespace lithoscan::test {

class SimProcess {
public:
    SimProcess(const std::filesystem::path& dir, const std::vector<std::string>& args) : log_(dir / "sim.txt") {
        motion_ = dir / "motion";
        sensors_ = dir / "sensors";
        std::vector<std::string> all = {LITHOSCAN_GANTRY_SIM, "--motion-link", motion_.string(), "--sensors-link", sensors_.string()};
        all.insert(all.end(), args.begin(), args.end());
        std::error_code ec;
        std::filesystem::remove(log_, ec);  // an earlier simulator's "ready" must not count
        pid_ = ::fork();
        if (pid_ == 0) {
            const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            ::dup2(fd, 1);
            ::dup2(fd, 2);
            std::vector<char*> argv;
            for (auto& a : all) argv.push_back(a.data());
            argv.push_back(nullptr);
            ::execv(argv[0], argv.data());
            ::_exit(127);
        }
        // The scene is built before the links appear; wait for "ready".
        for (int i = 0; i < 1200 && !ready(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ~SimProcess() {
        if (pid_ > 0) {
            ::kill(pid_, SIGTERM);
            int status = 0;
            for (int i = 0; i < 100; ++i) {
                if (::waitpid(pid_, &status, WNOHANG) == pid_) return;
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, &status, 0);
        }
    }
    SimProcess(const SimProcess&) = delete;
    SimProcess& operator=(const SimProcess&) = delete;

    bool ready() const { return slurp(log_).find("ready") != std::string::npos; }
    std::string log() const { return slurp(log_); }
    std::string motion() const { return motion_.string(); }
    std::string sensors() const { return sensors_.string(); }

private:
    std::filesystem::path log_, motion_, sensors_;
    pid_t pid_ = -1;
};

}  // namespace lithoscan::test
