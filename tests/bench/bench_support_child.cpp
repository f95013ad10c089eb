#include "bench_support_child.h"

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string_view>

#include <malloc.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <tbb/global_control.h>

namespace lithoscan::bench {
namespace {

double cpuSecondsSelf() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
    return seconds(u.ru_utime) + seconds(u.ru_stime);
}

// What the child writes to the pipe before its message and figures.
struct Header {
    ChildOutcome outcome;
    StepUsage usage;
    std::uint32_t messageBytes;
    std::uint32_t payloadBytes;
};

bool writeAll(int fd, const void* data, std::size_t n) {
    const char* p = static_cast<const char*>(data);
    while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return false;
        p += w;
        n -= static_cast<std::size_t>(w);
    }
    return true;
}

[[noreturn]] void childMain(int fd, const std::function<std::string(StepMeter&)>& job) {
    Header h{ChildOutcome::Failed, {}, 0, 0};
    std::string message, payload;
    try {
        StepMeter meter;
        payload = job(meter);
        if (!meter.stopped()) throw std::logic_error("the job never called StepMeter::stop()");
        h.outcome = ChildOutcome::Ok;
        h.usage = meter.usage();
    } catch (const std::exception& e) {
        message = e.what();
    } catch (...) {
        message = "an exception that is not a std::exception";
    }
    h.messageBytes = static_cast<std::uint32_t>(message.size());
    h.payloadBytes = static_cast<std::uint32_t>(payload.size());
    const bool sent = writeAll(fd, &h, sizeof h) && writeAll(fd, message.data(), message.size()) &&
                      writeAll(fd, payload.data(), payload.size());
    // _exit, not exit: the parent's atexit handlers and static destructors (and its unflushed
    // stdio buffers) belong to the parent.
    ::_exit(sent ? 0 : 3);
}

// Joins the parent's TBB worker threads before a fork (see runInChild).
void joinTbbWorkers() {
    tbb::task_scheduler_handle handle{tbb::attach{}};
    if (!tbb::finalize(handle, std::nothrow))
        std::fprintf(stderr, "warning: TBB workers could not be joined before fork; the child may run with fewer threads\n");
}

}  // namespace

void StepMeter::start() {
    if (started_) throw std::logic_error("StepMeter::start() called twice");
    started_ = true;
    usage_.baselineBytes = residentBytes();
    cpuStart_ = cpuSecondsSelf();
    wallStart_ = std::chrono::steady_clock::now();
}

void StepMeter::stop() {
    const auto wallEnd = std::chrono::steady_clock::now();
    if (!started_ || stopped_) throw std::logic_error("StepMeter::stop() without a matching start()");
    stopped_ = true;
    usage_.wallSeconds = std::chrono::duration<double>(wallEnd - wallStart_).count();
    usage_.cpuSeconds = cpuSecondsSelf() - cpuStart_;
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    usage_.peakBytes = static_cast<std::int64_t>(u.ru_maxrss) * 1024 - usage_.baselineBytes;  // ru_maxrss is in KiB
}

std::int64_t residentBytes() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (std::string_view(line).starts_with("VmRSS:")) return std::stoll(line.substr(6)) * 1024;  // "VmRSS:  123 kB"
    }
    return 0;
}

void releaseFreeMemory() { ::malloc_trim(0); }

ChildRun runInChild(const std::function<std::string(StepMeter&)>& job, std::chrono::seconds timeout) {
    joinTbbWorkers();
    releaseFreeMemory();
    std::fflush(stdout);
    std::fflush(stderr);

    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        throw std::runtime_error("fork failed");
    }
    if (pid == 0) {
        ::close(fds[0]);
        childMain(fds[1], job);
    }
    ::close(fds[1]);

    // Read until the child closes the pipe (it exits) or the time is up.
    ChildRun run;
    std::string bytes;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    bool timedOut = false;
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            timedOut = true;
            break;
        }
        pollfd p{fds[0], POLLIN, 0};
        const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 60'000)));
        if (ready < 0 && errno == EINTR) continue;
        if (ready <= 0) continue;
        char buffer[65536];
        const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        bytes.append(buffer, static_cast<std::size_t>(n));
    }
    ::close(fds[0]);
    if (timedOut) ::kill(pid, SIGKILL);

    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (timedOut) {
        run.outcome = ChildOutcome::TimedOut;
        run.message = "timed out after " + std::to_string(timeout.count()) + " s";
        return run;
    }
    if (WIFSIGNALED(status)) {
        run.outcome = ChildOutcome::Crashed;
        run.message = std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
                      ::strsignal(WTERMSIG(status)) + ")";
        return run;
    }
    Header h{};
    if (bytes.size() < sizeof h) {
        run.outcome = ChildOutcome::Crashed;
        run.message = "exited with status " + std::to_string(WEXITSTATUS(status)) + " before reporting";
        return run;
    }
    std::memcpy(&h, bytes.data(), sizeof h);
    if (bytes.size() != sizeof h + h.messageBytes + h.payloadBytes) {
        run.outcome = ChildOutcome::Crashed;
        run.message = "sent an incomplete report";
        return run;
    }
    run.outcome = h.outcome;
    run.usage = h.usage;
    run.message = bytes.substr(sizeof h, h.messageBytes);
    run.payload = bytes.substr(sizeof h + h.messageBytes, h.payloadBytes);
    return run;
}

}  // namespace lithoscan::bench
