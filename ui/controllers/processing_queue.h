// ProcessingQueue: the processing page's queue (issue 15, "Processing"; seed paper section III:
// per artifact the four views merged, the surface reconstructed with Gopi's triangulation and
// the layer slicing, the holes filled). The confirmed groups go to core's session job
// (pipeline::processConfirmedGroups) in a worker (QtConcurrent::run with a QPromise); the job
// runs the artifacts in its own TBB workers. A row per artifact shows its stage and progress,
// taken from the workers by a timer (10 Hz) rather than a signal per report; Cancel stops one
// artifact (its own stop token) or all, within a second; a failure stays on its row with its
// message while the others go on; each result is stored in the catalogue as it finishes.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <stop_token>
#include <vector>

#include <QAbstractTableModel>
#include <QFutureWatcher>
#include <QString>
#include <QTimer>

#include "pipeline/session_job.h"

namespace lithoscan::ui {

class ProcessingQueue : public QAbstractTableModel {
    Q_OBJECT

public:
    enum Column { Artifact, Stage, Progress, Result, ColumnCount };
    enum class RowState { Waiting, Running, Done, Failed, Cancelled };
    static constexpr int ProgressRole = Qt::UserRole + 1;  // 0..100

    explicit ProcessingQueue(QObject* parent = nullptr);
    ~ProcessingQueue() override;  // cancels and waits

    // Starts the job: one row per group (named by its inventory number, else "group N").
    // job.onArtifact is the queue's; job.session, out, catalogue and inventories are the caller's.
    void start(pipeline::SessionProcessing job, std::shared_ptr<const pipeline::SessionBoard> board, proc::GroupingResult groups);
    bool running() const { return watcher_.isRunning(); }
    void cancel(int row);
    void cancelAll();

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

    RowState rowState(int row) const;
    QString rowName(int row) const;
    QString rowMessage(int row) const;  // the failure, or the result's figures
    QString outputFolder() const { return out_; }

signals:
    void artifactFinished(int row, bool ok, const QString& message);
    void finished(int done, int failed, int cancelled);
    void logMessage(const QString& line);

private:
    struct Row {
        QString name, stage, message;
        double fraction = 0;
        RowState state = RowState::Waiting;
    };
    struct Shared;  // what the workers write, under its mutex
    void refresh();

    std::vector<Row> rows_;
    std::shared_ptr<Shared> shared_;
    QString out_;
    QFutureWatcher<void> watcher_;
    QTimer refreshTimer_;
};

}  // namespace lithoscan::ui
