// The processing page's queue (processing_queue.h).
#include "controllers/processing_queue.h"

#include <QColor>
#include <QPromise>
#include <QtConcurrent/QtConcurrentRun>

#include "base/error.h"
#include "base/thread_priority.h"

namespace lithoscan::ui {

struct ProcessingQueue::Shared {
    std::mutex mutex;
    struct Report {
        double fraction = 0;
        std::string stage;
        bool started = false, finished = false, ok = false, cancelled = false;
        std::string message;
        bool announced = false;  // artifactFinished emitted (GUI thread only)
    };
    std::vector<Report> reports;
    std::vector<std::stop_source> stops;  // one per artifact
    std::stop_source all;
    std::string jobError;
};

ProcessingQueue::ProcessingQueue(QObject* parent) : QAbstractTableModel(parent) {
    refreshTimer_.setInterval(100);
    connect(&refreshTimer_, &QTimer::timeout, this, &ProcessingQueue::refresh);
    connect(&watcher_, &QFutureWatcher<void>::finished, this, [this] {
        refresh();
        refreshTimer_.stop();
        int done = 0, failed = 0, cancelled = 0;
        for (const Row& r : rows_) {
            done += r.state == RowState::Done;
            failed += r.state == RowState::Failed;
            cancelled += r.state == RowState::Cancelled;
        }
        {
            std::lock_guard lock(shared_->mutex);
            if (!shared_->jobError.empty()) emit logMessage(tr("Processing stopped: %1").arg(QString::fromStdString(shared_->jobError)));
        }
        emit logMessage(tr("Processing finished: %1 artifacts done, %2 failed, %3 cancelled.").arg(done).arg(failed).arg(cancelled));
        emit finished(done, failed, cancelled);
    });
}

ProcessingQueue::~ProcessingQueue() {
    if (shared_) cancelAll();
    watcher_.waitForFinished();
}

void ProcessingQueue::start(pipeline::SessionProcessing job, std::shared_ptr<const pipeline::SessionBoard> board,
                            proc::GroupingResult groups) {
    if (running()) return;
    out_ = QString::fromStdString(job.out.string());  // before the reset: the page's summary names it
    beginResetModel();
    rows_.assign(groups.groups.size(), Row{});
    for (std::size_t k = 0; k < rows_.size(); ++k) {
        const auto typed = job.inventories.find(static_cast<int>(k));
        rows_[k].name = typed != job.inventories.end() ? QString::fromStdString(typed->second) : tr("group %1").arg(k + 1);
        rows_[k].stage = tr("waiting");
    }
    endResetModel();
    shared_ = std::make_shared<Shared>();
    shared_->reports.resize(rows_.size());
    shared_->stops.resize(rows_.size());

    auto shared = shared_;
    job.pipeline.onArtifactProgress = [shared](int group, double fraction, std::string_view stage) {
        std::lock_guard lock(shared->mutex);
        auto& r = shared->reports.at(static_cast<std::size_t>(group));
        r.started = true;
        r.fraction = fraction;
        r.stage.assign(stage);
    };
    job.pipeline.artifactStop = [shared](int group) { return shared->stops.at(static_cast<std::size_t>(group)).get_token(); };
    job.onArtifact = [shared](const proc::ArtifactOutput& a) {
        std::lock_guard lock(shared->mutex);
        auto& r = shared->reports.at(static_cast<std::size_t>(a.record.group));
        r.finished = true;
        r.ok = a.record.ok;
        r.cancelled = !a.record.ok && a.record.error == "cancelled";  // core's word for an artifact cancelled alone
        r.fraction = 1;
        r.message = a.record.ok ? std::to_string(a.record.triangles) + " triangles, " + std::to_string(a.record.holesFilled) + " of " +
                                      std::to_string(a.record.holesFound) + " holes filled"
                                : a.record.error;
    };
    refreshTimer_.start();
    emit logMessage(tr("Processing %1 artifacts in worker threads...").arg(rows_.size()));
    watcher_.setFuture(QtConcurrent::run([job = std::move(job), board = std::move(board), groups = std::move(groups), shared](QPromise<void>& promise) {
        runThisThreadInBackground();  // below the UI and the GL driver (base/thread_priority.h)
        const BackgroundTbbWorkers helpers;
        const lithoscan::Progress progress([&promise](double f, std::string_view) { promise.setProgressValue(static_cast<int>(f * 1000)); },
                                shared->all.get_token());
        try {
            pipeline::processConfirmedGroups(job, *board, groups, progress);
        } catch (const Cancelled&) {
            // The rows not reached stay "cancelled" (refresh marks them).
        } catch (const Error& e) {
            std::lock_guard lock(shared->mutex);
            shared->jobError = e.what();
        }
    }));
}

void ProcessingQueue::cancel(int row) {
    if (!shared_ || row < 0 || row >= rowCount()) return;
    std::lock_guard lock(shared_->mutex);
    shared_->stops[static_cast<std::size_t>(row)].request_stop();
    emit logMessage(tr("Cancelling %1...").arg(rows_[static_cast<std::size_t>(row)].name));
}

void ProcessingQueue::cancelAll() {
    if (!shared_) return;
    std::lock_guard lock(shared_->mutex);
    for (auto& s : shared_->stops) s.request_stop();
    shared_->all.request_stop();
}

void ProcessingQueue::refresh() {
    if (!shared_) return;
    std::vector<std::pair<int, bool>> finishedNow;
    {
        std::lock_guard lock(shared_->mutex);
        const bool jobOver = watcher_.isFinished();
        for (std::size_t k = 0; k < rows_.size(); ++k) {
            auto& rep = shared_->reports[k];
            Row& row = rows_[k];
            if (rep.finished) {
                row.state = rep.ok ? RowState::Done : rep.cancelled ? RowState::Cancelled : RowState::Failed;
                row.stage = rep.ok ? tr("stored") : rep.cancelled ? tr("cancelled") : tr("failed");
                row.message = QString::fromStdString(rep.message);
                row.fraction = 1;
                if (!rep.announced) rep.announced = true, finishedNow.emplace_back(static_cast<int>(k), rep.ok);
            } else if (jobOver && !shared_->jobError.empty()) {
                // The job itself failed (its output folder, its catalogue): not the curator's cancel.
                row.state = RowState::Failed;
                row.stage = tr("failed");
                row.message = QString::fromStdString(shared_->jobError);
            } else if (jobOver) {
                row.state = RowState::Cancelled;
                row.stage = tr("cancelled");
            } else if (rep.started) {
                row.state = RowState::Running;
                // Artifacts are stored in board order: one computed early waits for those before it.
                row.stage = rep.stage == "done" ? tr("done, to be stored") : QString::fromStdString(rep.stage);
                row.fraction = rep.fraction;
            }
        }
    }
    if (!rows_.empty()) emit dataChanged(index(0, 0), index(rowCount() - 1, ColumnCount - 1));
    for (auto [row, ok] : finishedNow) {
        const Row& r = rows_[static_cast<std::size_t>(row)];
        emit logMessage(ok ? tr("%1: %2").arg(r.name, r.message) : tr("%1 %2: %3").arg(r.name, r.stage, r.message));
        emit artifactFinished(row, ok, r.message);
    }
}

int ProcessingQueue::rowCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : static_cast<int>(rows_.size()); }
int ProcessingQueue::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : ColumnCount; }

QVariant ProcessingQueue::data(const QModelIndex& index, int role) const {
    if (!index.isValid() || index.row() >= rowCount()) return {};
    const Row& r = rows_[static_cast<std::size_t>(index.row())];
    if (role == ProgressRole) return static_cast<int>(r.fraction * 100 + 0.5);
    if (role == Qt::DisplayRole) {
        switch (index.column()) {
            case Artifact: return r.name;
            case Stage: return r.stage;
            case Progress: return QStringLiteral("%1 %").arg(static_cast<int>(r.fraction * 100 + 0.5));
            case Result: return r.message;
        }
    }
    if (role == Qt::ForegroundRole && r.state == RowState::Failed) return QColor(180, 40, 20);
    if (role == Qt::ToolTipRole && index.column() == Result) return r.message;
    return {};
}

QVariant ProcessingQueue::headerData(int section, Qt::Orientation orientation, int role) const {
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return QAbstractTableModel::headerData(section, orientation, role);
    switch (section) {
        case Artifact: return tr("Artifact");
        case Stage: return tr("Stage");
        case Progress: return tr("Progress");
        case Result: return tr("Result");
    }
    return {};
}

ProcessingQueue::RowState ProcessingQueue::rowState(int row) const { return rows_.at(static_cast<std::size_t>(row)).state; }
QString ProcessingQueue::rowName(int row) const { return rows_.at(static_cast<std::size_t>(row)).name; }
QString ProcessingQueue::rowMessage(int row) const { return rows_.at(static_cast<std::size_t>(row)).message; }

}  // namespace lithoscan::ui
