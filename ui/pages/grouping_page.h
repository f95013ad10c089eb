// The grouping page (issue 15, "Grouping"; seed paper section III): the board seen from above
// with the groups outlined and numbered, flagged ones in red; click a group to select it; merge,
// split with a lasso, exclude; inventory numbers typed in the table or from a numbering pattern;
// confirm sends the groups to processing. The edits are GroupingModel's.
#pragma once

#include <memory>

#include <QWidget>

class QLabel;
class QLineEdit;
class QPushButton;
class QTableView;

namespace lithoscan::ui {

class BoardOverlay;
class GroupingModel;
class PointFeeder;
class PointStreamActor;
class VtkViewport;

class GroupingPage : public QWidget {
    Q_OBJECT

public:
    GroupingPage(GroupingModel& model, QWidget* parent = nullptr);
    ~GroupingPage() override;
    VtkViewport* viewport() const { return view_; }
    QString pattern() const;
    void setPattern(const QString& pattern);

signals:
    void confirmed();
    void logMessage(const QString& line);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void redraw();
    void redrawOverlay();
    std::vector<int> selectedRows() const;
    GroupingModel& model_;
    VtkViewport* view_;
    std::unique_ptr<PointStreamActor> cloud_;
    PointFeeder* feeder_;  // draws the board a slice per frame (point_feeder.h)
    std::unique_ptr<BoardOverlay> overlay_;
    QTableView* table_;
    QPushButton *merge_, *split_, *exclude_, *number_, *confirm_;
    QLineEdit* pattern_;
    QLabel* summary_;
    bool lassoActive_ = false;
    std::vector<std::array<double, 2>> lasso_;
};

}  // namespace lithoscan::ui
