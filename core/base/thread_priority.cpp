// Per-thread priority (thread_priority.h). Linux keeps a nice value per thread: setpriority()
// with PRIO_PROCESS and a thread id changes that thread alone.
#include "base/thread_priority.h"

#include <cerrno>

#include <tbb/task_scheduler_observer.h>

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace lithoscan {

#if defined(__linux__)
namespace {
id_t threadId() noexcept { return static_cast<id_t>(::syscall(SYS_gettid)); }
}  // namespace

int thisThreadsNice() noexcept {
    errno = 0;
    const int nice = ::getpriority(PRIO_PROCESS, threadId());
    return errno == 0 ? nice : 0;
}

void runThisThreadInBackground(int nice) noexcept {
    if (thisThreadsNice() >= nice) return;
    // Lowering one's own priority needs no privilege; a failure only leaves it as it was.
    (void)::setpriority(PRIO_PROCESS, threadId(), nice);
}
#else
int thisThreadsNice() noexcept { return 0; }
void runThisThreadInBackground(int) noexcept {}
#endif

// Notified whenever a thread enters the arena of the thread that made it (tbb docs:
// task_scheduler_observer), before that thread runs any of the arena's tasks.
struct BackgroundTbbWorkers::Observer : tbb::task_scheduler_observer {
    Observer() { observe(true); }
    ~Observer() override { observe(false); }
    void on_scheduler_entry(bool isWorker) override {
        if (isWorker) runThisThreadInBackground();
    }
};

BackgroundTbbWorkers::BackgroundTbbWorkers() : observer_(std::make_unique<Observer>()) {}
BackgroundTbbWorkers::~BackgroundTbbWorkers() = default;

}  // namespace lithoscan
