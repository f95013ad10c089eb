// Wall-clock timing of a pipeline's stages, for their reports (seconds per stage in --json and
// in the benchmarks): one clock and one way to read it, instead of a helper per file.
#pragma once

#include <chrono>

namespace lithoscan {

// Seconds since construction (or the last restart), on the steady clock.
class Stopwatch {
public:
    Stopwatch() noexcept : start_(std::chrono::steady_clock::now()) {}
    double seconds() const noexcept {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }
    void restart() noexcept { start_ = std::chrono::steady_clock::now(); }

private:
    std::chrono::steady_clock::time_point start_;
};

// Adds the seconds of its scope to a report's field (a stage that runs more than once, such as
// one per layer, adds up).
class ScopedTimer {
public:
    explicit ScopedTimer(double& into) noexcept : into_(into) {}
    ~ScopedTimer() { into_ += watch_.seconds(); }
    ScopedTimer(const ScopedTimer&) = delete;
    ScopedTimer& operator=(const ScopedTimer&) = delete;

private:
    double& into_;
    Stopwatch watch_;
};

}  // namespace lithoscan
