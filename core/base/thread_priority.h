// Background work below the UI's priority (issue 15: the UI thread never stalls more than 50 ms).
//
// On a desktop with few cores the scan's decoding, the pipeline's workers, mesh loads and the
// demo gantry compete for the CPU with the UI thread and with the GL driver's own threads (Mesa's
// llvmpipe rasterises every frame on threads of its process). Under Linux's fair scheduler they
// all get equal shares, so a frame waits for its rasteriser threads behind the workers: measured,
// a main-window repaint took 46 ms while two workers processed, and a scan frame up to 88 ms.
// A worker that calls this first runs at a lower priority (nice 10: about a tenth of a nice-0
// thread's share when both want the CPU), and still has every cycle that the UI leaves idle.
#pragma once

#include <memory>

namespace lithoscan {

// The nice value background threads run at.
inline constexpr int kBackgroundNice = 10;

// Lowers the calling thread's priority to `nice` (Linux: per thread, and inherited by threads and
// processes it starts afterwards). Never raises it; does nothing where the system has no per-thread
// priority. Safe to call again on a pooled thread.
void runThisThreadInBackground(int nice = kBackgroundNice) noexcept;

// The calling thread's nice value (0 where unknown): for the tests.
int thisThreadsNice() noexcept;

// While one lives, the oneTBB workers that join the calling thread's task arena (its
// parallel_for's helpers) run in the background too. oneTBB starts its workers once, from
// whichever thread first needed them, so they do not inherit a background thread's priority;
// measured, one ran at nice 0 beside niced processing workers. Lowered workers stay lowered:
// in this program TBB runs background work only.
class BackgroundTbbWorkers {
public:
    BackgroundTbbWorkers();
    ~BackgroundTbbWorkers();
    BackgroundTbbWorkers(const BackgroundTbbWorkers&) = delete;
    BackgroundTbbWorkers& operator=(const BackgroundTbbWorkers&) = delete;

private:
    struct Observer;
    std::unique_ptr<Observer> observer_;
};

}  // namespace lithoscan
