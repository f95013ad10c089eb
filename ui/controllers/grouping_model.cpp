// The grouping page's table and edits (grouping_model.h).
#include "controllers/grouping_model.h"

#include <QColor>
#include <QtConcurrent/QtConcurrentRun>

#include <cmath>

#include "base/error.h"
#include "base/thread_priority.h"
#include "catalogue/catalogue_transfer.h"
#include "processing/group_edits.h"

namespace lithoscan::ui {

GroupingModel::GroupingModel(QObject* parent) : QAbstractTableModel(parent) {
    connect(&watcher_, &QFutureWatcher<Loaded>::finished, this, [this] {
        Loaded r = watcher_.result();
        if (!r.error.isEmpty()) {
            emit failed(r.error);
            return;
        }
        setBoard(std::move(r.board), std::move(r.groups));
        emit loaded();
    });
}

void GroupingModel::loadSession(const QString& sessionFolder, const proc::GroupingOptions& options) {
    session_ = sessionFolder;
    watcher_.setFuture(QtConcurrent::run([folder = sessionFolder.toStdString(), options] {
        runThisThreadInBackground();
        const BackgroundTbbWorkers helpers;
        Loaded r;
        try {
            auto board = std::make_shared<pipeline::SessionBoard>(pipeline::readSessionBoard(folder));
            r.groups = proc::groupArtifacts(board->points, options);
            r.board = std::move(board);
        } catch (const Error& e) {
            r.error = QString::fromStdString(e.what());
        }
        return r;
    }));
}

void GroupingModel::setBoard(std::shared_ptr<const pipeline::SessionBoard> board, proc::GroupingResult groups) {
    board_ = std::move(board);
    replace(std::move(groups), {});
}

void GroupingModel::replace(proc::GroupingResult groups, std::vector<QString> inventories) {
    beginResetModel();
    groups_ = std::move(groups);
    inventories.resize(groups_.groups.size());
    inventories_ = std::move(inventories);
    endResetModel();
    if (confirmed_) {
        confirmed_ = false;
        emit confirmedChanged(false);
    }
    emit groupsChanged();
}

int GroupingModel::rowCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : static_cast<int>(groups_.groups.size()); }
int GroupingModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : ColumnCount; }

QVariant GroupingModel::data(const QModelIndex& index, int role) const {
    if (!index.isValid() || index.row() >= rowCount()) return {};
    const proc::Group& g = groups_.groups[static_cast<std::size_t>(index.row())];
    if (role == Qt::DisplayRole || role == Qt::EditRole) {
        switch (index.column()) {
            case Number: return g.id + 1;
            case Inventory: return inventories_[static_cast<std::size_t>(index.row())];
            case Points: return static_cast<qulonglong>(g.points.size());
            case Size: {
                const Eigen::Vector3f s = g.bounds.size();
                return tr("%1 x %2 x %3 mm").arg(s.x(), 0, 'f', 1).arg(s.y(), 0, 'f', 1).arg(s.z(), 0, 'f', 1);
            }
            case Flags: return QString::fromStdString(g.describeFlags());
        }
    }
    if (role == Qt::ToolTipRole && index.column() == Flags && g.flagged())
        return tr("Look at this group: merge it with its neighbour if it is one artifact, or split it with the lasso if it is two.");
    if (role == Qt::ForegroundRole && g.flagged()) return QColor(180, 40, 20);
    return {};
}

QVariant GroupingModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return QAbstractTableModel::headerData(section, orientation, role);
    switch (section) {
        case Number: return tr("Group");
        case Inventory: return tr("Inventory number");
        case Points: return tr("Points");
        case Size: return tr("Size on the board");
        case Flags: return tr("Check");
    }
    return {};
}

Qt::ItemFlags GroupingModel::flags(const QModelIndex& index) const {
    Qt::ItemFlags f = QAbstractTableModel::flags(index);
    if (index.column() == Inventory) f |= Qt::ItemIsEditable;
    return f;
}

bool GroupingModel::setData(const QModelIndex& index, const QVariant& value, int role) {
    if (role != Qt::EditRole || index.column() != Inventory || index.row() >= rowCount()) return false;
    setInventory(index.row(), value.toString());
    return true;
}

void GroupingModel::setInventory(int row, const QString& inventory) {
    if (row < 0 || row >= rowCount()) return;
    inventories_[static_cast<std::size_t>(row)] = inventory.trimmed();
    const QModelIndex i = index(row, Inventory);
    emit dataChanged(i, i);
}

QString GroupingModel::inventory(int row) const {
    return row >= 0 && row < rowCount() ? inventories_[static_cast<std::size_t>(row)] : QString();
}

bool GroupingModel::merge(const std::vector<int>& rows) {
    if (!board_) {
        error_ = tr("There are no groups to merge: no board has been read.");
        return false;
    }
    try {
        proc::GroupingResult r = proc::mergeGroups(groups_, board_->points, rows);
        std::vector<QString> inv;
        const int first = *std::min_element(rows.begin(), rows.end());
        for (int k = 0; k < rowCount(); ++k)
            if (k == first || std::find(rows.begin(), rows.end(), k) == rows.end()) inv.push_back(inventories_[static_cast<std::size_t>(k)]);
        replace(std::move(r), std::move(inv));
        return true;
    } catch (const Error& e) {
        error_ = QString::fromStdString(e.what());
        return false;
    }
}

bool GroupingModel::split(int row, const std::vector<Eigen::Vector2d>& lasso) {
    if (!board_) {
        error_ = tr("There is no group to split: no board has been read.");
        return false;
    }
    try {
        proc::GroupingResult r = proc::splitGroup(groups_, board_->points, row, lasso);
        std::vector<QString> inv = inventories_;
        inv.insert(inv.begin() + row + 1, QString());
        replace(std::move(r), std::move(inv));
        return true;
    } catch (const Error& e) {
        error_ = QString::fromStdString(e.what());
        return false;
    }
}

bool GroupingModel::exclude(const std::vector<int>& rows) {
    try {
        proc::GroupingResult r = proc::excludeGroups(groups_, rows);
        std::vector<QString> inv;
        for (int k = 0; k < rowCount(); ++k)
            if (std::find(rows.begin(), rows.end(), k) == rows.end()) inv.push_back(inventories_[static_cast<std::size_t>(k)]);
        replace(std::move(r), std::move(inv));
        return true;
    } catch (const Error& e) {
        error_ = QString::fromStdString(e.what());
        return false;
    }
}

bool GroupingModel::number(const QString& pattern, int first) {
    std::vector<QString> numbered;
    try {
        for (int k = 0; k < rowCount(); ++k) numbered.push_back(QString::fromStdString(cat::formatInventory(pattern.toStdString(), first + k)));
    } catch (const Error& e) {
        error_ = QString::fromStdString(e.what());
        return false;
    }
    inventories_ = std::move(numbered);
    if (rowCount()) emit dataChanged(index(0, Inventory), index(rowCount() - 1, Inventory));
    return true;
}

int GroupingModel::groupAt(double x, double y) const {
    int best = -1;
    double bestArea = 1e300;
    for (const proc::Group& g : groups_.groups) {
        if (x < g.bounds.min.x() || x > g.bounds.max.x() || y < g.bounds.min.y() || y > g.bounds.max.y()) continue;
        const Eigen::Vector3f s = g.bounds.size();
        const double area = static_cast<double>(s.x()) * s.y();
        if (area < bestArea) bestArea = area, best = g.id;  // the smaller of nested boxes
    }
    return best;
}

std::map<int, std::string> GroupingModel::inventories() const {
    std::map<int, std::string> out;
    for (int k = 0; k < rowCount(); ++k)
        if (!inventories_[static_cast<std::size_t>(k)].isEmpty()) out[k] = inventories_[static_cast<std::size_t>(k)].toStdString();
    return out;
}

void GroupingModel::confirm() {
    if (confirmed_) return;
    confirmed_ = true;
    emit confirmedChanged(true);
}

}  // namespace lithoscan::ui
