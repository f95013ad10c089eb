// SQLite's WAL checkpoint in a thread of its own (wal_checkpointer.h).
#include "catalogue/wal_checkpointer.h"

#include <atomic>

#include <QSqlDatabase>
#include <QSqlQuery>
#include <QString>

namespace lithoscan::cat::db {
namespace {
std::atomic<int> checkpointerCounter{0};
}

WalCheckpointer::WalCheckpointer(std::string path, int busyTimeoutMs)
    : path_(std::move(path)), busyTimeoutMs_(busyTimeoutMs), thread_([this] { run(); }) {}

WalCheckpointer::~WalCheckpointer() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_one();
    thread_.join();
}

void WalCheckpointer::request() {
    {
        std::lock_guard lock(mutex_);
        pending_ = true;
    }
    wake_.notify_one();
}

void WalCheckpointer::drain() {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [this] { return !pending_ && !running_; });
}

void WalCheckpointer::run() {
    // Qt SQL connections belong to the thread that opens them: this one is the thread's own.
    const QString name = QStringLiteral("lithoscan-checkpoint-%1").arg(checkpointerCounter.fetch_add(1));
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), name);
        db.setDatabaseName(QString::fromStdString(path_));
        db.setConnectOptions(QStringLiteral("QSQLITE_BUSY_TIMEOUT=%1").arg(busyTimeoutMs_));
        const bool open = db.open();
        if (open) QSqlQuery(db).exec(QStringLiteral("PRAGMA synchronous = FULL"));
        std::unique_lock lock(mutex_);
        for (;;) {
            wake_.wait(lock, [this] { return pending_ || stopping_; });
            if (pending_) {
                pending_ = false;
                running_ = true;
                lock.unlock();
                // PASSIVE: copies what no reader still needs and returns; busy is not an error.
                // Should it not run at all (the file cannot be opened here), the log stays and
                // SQLite checkpoints it when the last connection closes.
                if (open) QSqlQuery(db).exec(QStringLiteral("PRAGMA wal_checkpoint(PASSIVE)"));
                lock.lock();
                running_ = false;
            }
            if (!pending_) idle_.notify_all();
            if (stopping_ && !pending_) break;
        }
        db.close();
    }
    QSqlDatabase::removeDatabase(name);
}

}  // namespace lithoscan::cat::db
