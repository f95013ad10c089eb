// Measuring one step of a benchmark in a forked child process, so that each step's peak
// resident memory is its own: a process's high-water mark (ru_maxrss) only ever grows, so steps
// measured one after another in the same process would inherit each other's peaks.
//
// The child starts as a copy of the parent, so data the parent prepared before forking (the
// input cloud, the ground truth) is resident in the child from the start and counts as its
// baseline. The job brackets the step it measures with StepMeter::start() and stop(); the peak
// is ru_maxrss at stop() minus VmRSS at start(), so verification work the job does after stop()
// (topology, distances) does not count. The figures come back to the parent through a pipe.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <type_traits>

namespace lithoscan::bench {

// What one measured step cost.
struct StepUsage {
    double wallSeconds = 0;
    double cpuSeconds = 0;         // user + system over all threads of the child
    std::int64_t baselineBytes = 0;  // VmRSS when the step started
    std::int64_t peakBytes = 0;      // ru_maxrss when it ended, minus the baseline
};

// Brackets the measured step inside the job. Call start() once the inputs are ready and stop()
// as soon as the step has produced its result (the result is still alive: it is part of the
// step's footprint).
class StepMeter {
public:
    void start();
    void stop();
    const StepUsage& usage() const noexcept { return usage_; }
    bool stopped() const noexcept { return stopped_; }

private:
    std::chrono::steady_clock::time_point wallStart_{};
    double cpuStart_ = 0;
    bool started_ = false, stopped_ = false;
    StepUsage usage_;
};

enum class ChildOutcome { Ok, Failed, TimedOut, Crashed };

struct ChildRun {
    ChildOutcome outcome = ChildOutcome::Crashed;
    std::string message;  // the exception's text, the signal, or the timeout
    StepUsage usage;
    std::string payload;  // the job's figures, as bytes
};

// Forks, runs job(meter) in the child and returns what it measured. The job returns its
// figures as bytes; an exception in the child comes back as Failed with its message. A child
// that runs longer than `timeout` is killed (TimedOut).
//
// oneTBB is not fork-safe: a child forked while the parent's worker threads exist inherits a
// scheduler that believes in threads the child does not have. So the parent's TBB workers are
// joined (tbb::finalize) before every fork; the child and, later, the parent start new ones.
ChildRun runInChild(const std::function<std::string(StepMeter&)>& job, std::chrono::seconds timeout);

// The same for a job whose figures are a trivially copyable struct.
template <class Figures>
struct ChildResult {
    ChildOutcome outcome = ChildOutcome::Crashed;
    std::string message;
    StepUsage usage;
    Figures figures{};
    bool ok() const noexcept { return outcome == ChildOutcome::Ok; }
};

template <class Figures, class Job>
ChildResult<Figures> runFiguresInChild(Job&& job, std::chrono::seconds timeout) {
    static_assert(std::is_trivially_copyable_v<Figures>, "figures travel through a pipe as bytes");
    ChildRun run = runInChild(
        [&](StepMeter& meter) {
            const Figures f = job(meter);
            return std::string(reinterpret_cast<const char*>(&f), sizeof f);
        },
        timeout);
    ChildResult<Figures> r{run.outcome, std::move(run.message), run.usage, {}};
    if (r.outcome == ChildOutcome::Ok) {
        if (run.payload.size() == sizeof(Figures)) {
            std::memcpy(&r.figures, run.payload.data(), sizeof(Figures));
        } else {
            r.outcome = ChildOutcome::Crashed;
            r.message = "child sent " + std::to_string(run.payload.size()) + " bytes of figures, expected " +
                        std::to_string(sizeof(Figures));
        }
    }
    return r;
}

// Resident set size of this process now (VmRSS), in bytes; 0 if /proc is unavailable.
std::int64_t residentBytes();

// Gives memory the allocator holds but no longer uses back to the system (malloc_trim), so that
// freed memory of earlier work is not silently reused by a measured step without showing up in
// its resident set.
void releaseFreeMemory();

}  // namespace lithoscan::bench
