// WalCheckpointer: SQLite's WAL checkpoint, in a thread of its own (issue 14: storing a mesh
// within 0.2 s).
//
// In WAL mode a commit is durable once its pages are in the write-ahead log and the log is
// synced (synchronous=FULL): https://sqlite.org/wal.html. A checkpoint later copies those pages
// into the database file, so that the log can start over. SQLite runs it by default inside the
// commit that pushes the log past 1000 pages: for a mesh of 300k triangles (17 MB of pages)
// that is every commit, and the writer waits for a second write and sync of the same 17 MB,
// as long again as the commit. Here the writing connection turns its automatic checkpoint off,
// and after each commit this thread runs a PASSIVE checkpoint on its own connection: it never
// blocks readers or writers, and what is committed is as safe as before (a crash mid-checkpoint
// leaves the log, which the next opening replays). The log grows only while checkpoints cannot
// keep up; the destructor runs the last one before the catalogue closes.
#pragma once

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace lithoscan::cat::db {

class WalCheckpointer {
public:
    WalCheckpointer(std::string path, int busyTimeoutMs);
    ~WalCheckpointer();
    WalCheckpointer(const WalCheckpointer&) = delete;
    WalCheckpointer& operator=(const WalCheckpointer&) = delete;

    // After a commit: copy the log into the database soon.
    void request();
    // Waits until no checkpoint is pending or running (tests, closing).
    void drain();

private:
    void run();
    std::string path_;
    int busyTimeoutMs_;
    std::mutex mutex_;
    std::condition_variable wake_, idle_;
    bool pending_ = false, running_ = false, stopping_ = false;
    std::thread thread_;
};

}  // namespace lithoscan::cat::db
