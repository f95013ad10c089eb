// base/thread_priority.h: background threads run below the UI's priority, and only the thread
// that asks is lowered (Linux keeps a nice value per thread).
#include "base/thread_priority.h"

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <thread>

using namespace lithoscan;

TEST(ThreadPriority, ABackgroundThreadIsLoweredAndTheOthersAreNot) {
    const int before = thisThreadsNice();
    int worker = -100, child = -100;
    std::thread t([&] {
        runThisThreadInBackground();
        worker = thisThreadsNice();
        runThisThreadInBackground(3);  // never raised again
        std::thread([&] { child = thisThreadsNice(); }).join();
    });
    t.join();
#if defined(__linux__)
    EXPECT_EQ(worker, before > kBackgroundNice ? before : kBackgroundNice);
    EXPECT_EQ(child, worker) << "a thread started by a background thread inherits its priority";
#endif
    EXPECT_EQ(thisThreadsNice(), before) << "the calling thread keeps its priority";
}

// oneTBB's workers, started by a thread at normal priority, are lowered when they help a
// background thread that holds a BackgroundTbbWorkers.
TEST(ThreadPriority, TbbWorkersThatHelpABackgroundThreadAreLowered) {
    auto niceOfEachThread = [] {
        std::mutex mutex;
        std::map<std::thread::id, int> nice;
        tbb::parallel_for(tbb::blocked_range<int>(0, 64, 1), [&](const tbb::blocked_range<int>&) {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
            std::lock_guard lock(mutex);
            nice[std::this_thread::get_id()] = thisThreadsNice();
        });
        return nice;
    };
    const int before = thisThreadsNice();
    const auto atStart = niceOfEachThread();  // the workers exist now, at the test's priority
    std::map<std::thread::id, int> inBackground;
    std::thread([&] {
        runThisThreadInBackground();
        const BackgroundTbbWorkers helpers;
        inBackground = niceOfEachThread();
    }).join();
    if (std::thread::hardware_concurrency() > 1) {
        EXPECT_GT(atStart.size(), 1u) << "no TBB worker helped";
        EXPECT_GT(inBackground.size(), 1u) << "no TBB worker helped the background thread";
    }
#if defined(__linux__)
    for (const auto& [id, nice] : inBackground) EXPECT_GE(nice, std::max(before, kBackgroundNice));
#endif
    EXPECT_EQ(thisThreadsNice(), before);
}
