// GroupingModel: the grouping page's table and edits (issue 15, "Grouping"; seed paper section
// III: the board's points divided into one group per object by a distance threshold, which the
// curator confirms). A row per group: its number, inventory number (editable), points, size on
// the board and the flags that ask for the curator's eye (too close, perhaps split, touching).
// Edits are core's (processing/group_edits.h): merge, split with a lasso, exclude; numbering
// fills the inventory numbers from a pattern such as 2026-LS-{n:04}. Reading and grouping a
// session run in a worker (QtConcurrent), never on the GUI thread.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include <QAbstractTableModel>
#include <QFutureWatcher>
#include <QString>

#include <Eigen/Core>

#include "pipeline/session_job.h"
#include "processing/grouping.h"

namespace lithoscan::ui {

class GroupingModel : public QAbstractTableModel {
    Q_OBJECT

public:
    enum Column { Number, Inventory, Points, Size, Flags, ColumnCount };

    explicit GroupingModel(QObject* parent = nullptr);

    // Reads the session and groups its points in a worker; loaded() or failed() follows.
    void loadSession(const QString& sessionFolder, const proc::GroupingOptions& options = {});
    bool loading() const { return watcher_.isRunning(); }
    // The same synchronously, for a board already read (tests, a resumed page).
    void setBoard(std::shared_ptr<const pipeline::SessionBoard> board, proc::GroupingResult groups);

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;
    Qt::ItemFlags flags(const QModelIndex& index) const override;
    bool setData(const QModelIndex& index, const QVariant& value, int role = Qt::EditRole) override;

    // Edits; false (and error() says why) when core refused. Rows are group ids.
    bool merge(const std::vector<int>& rows);
    bool split(int row, const std::vector<Eigen::Vector2d>& lasso);
    bool exclude(const std::vector<int>& rows);
    bool number(const QString& pattern, int first = 1);  // every group, in board order
    void setInventory(int row, const QString& inventory);
    QString inventory(int row) const;
    QString error() const { return error_; }

    // The group whose footprint holds the board point (x, y), or -1.
    int groupAt(double x, double y) const;

    QString sessionFolder() const { return session_; }
    const std::shared_ptr<const pipeline::SessionBoard>& board() const { return board_; }
    const proc::GroupingResult& groups() const { return groups_; }
    std::map<int, std::string> inventories() const;  // by group id, for the processing job
    bool confirmed() const { return confirmed_; }
    void confirm();

signals:
    void loaded();
    void failed(const QString& message);
    void groupsChanged();  // after any edit or load: the page redraws the board
    void confirmedChanged(bool confirmed);

private:
    void replace(proc::GroupingResult groups, std::vector<QString> inventories);

    QString session_, error_;
    std::shared_ptr<const pipeline::SessionBoard> board_;
    proc::GroupingResult groups_;
    std::vector<QString> inventories_;  // by row
    bool confirmed_ = false;
    struct Loaded {
        std::shared_ptr<const pipeline::SessionBoard> board;
        proc::GroupingResult groups;
        QString error;
    };
    QFutureWatcher<Loaded> watcher_;
};

}  // namespace lithoscan::ui
