// The grouping page (grouping_page.h).
#include "pages/grouping_page.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QLineEdit>
#include <QMouseEvent>
#include <QPushButton>
#include <QTableView>
#include <QVBoxLayout>

#include <algorithm>
#include <array>
#include <set>

#include "controllers/grouping_model.h"
#include "pages/colours.h"
#include "pages/page_layout.h"
#include "viewport/board_overlay.h"
#include "viewport/point_feeder.h"
#include "viewport/point_stream.h"
#include "viewport/vtk_viewport.h"

namespace lithoscan::ui {

GroupingPage::GroupingPage(GroupingModel& model, QWidget* parent) : QWidget(parent), model_(model) {
    setObjectName(QStringLiteral("groupingPage"));
    view_ = new VtkViewport(this);
    view_->setObjectName(QStringLiteral("groupingViewport"));
    view_->setBackground(QColor(30, 34, 40));
    view_->setInteractionMode(InteractionMode::TopDown);
    view_->installEventFilter(this);
    cloud_ = std::make_unique<PointStreamActor>();
    cloud_->setDisplayBudget(3'000'000);
    view_->add(*cloud_);
    feeder_ = new PointFeeder(*cloud_, *view_, this);
    connect(feeder_, &PointFeeder::finished, this, [this] {
        cloud_->settle();  // the board is complete: a point budget thins every part of it evenly
        view_->render();
    });
    overlay_ = std::make_unique<BoardOverlay>(*view_);
    overlay_->setBoard(1050, 550);

    table_ = new QTableView(this);
    table_->setObjectName(QStringLiteral("groupsTable"));
    table_->setModel(&model_);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->verticalHeader()->hide();
    merge_ = new QPushButton(tr("&Merge"), this);
    merge_->setObjectName(QStringLiteral("mergeGroups"));
    merge_->setToolTip(tr("Join the selected groups into one artifact (Ctrl+M)"));
    merge_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_M));
    split_ = new QPushButton(tr("&Split with lasso"), this);
    split_->setObjectName(QStringLiteral("splitGroup"));
    split_->setCheckable(true);
    split_->setToolTip(tr("Select one group, then draw around the part that is another artifact"));
    exclude_ = new QPushButton(tr("E&xclude"), this);
    exclude_->setObjectName(QStringLiteral("excludeGroups"));
    exclude_->setToolTip(tr("Leave the selected groups out (a label card, a tool to scan again) (Del)"));
    exclude_->setShortcut(QKeySequence::Delete);
    pattern_ = new QLineEdit(QStringLiteral("2026-LS-{n:04}"), this);
    pattern_->setObjectName(QStringLiteral("numberingPattern"));
    pattern_->setToolTip(tr("Inventory numbers from a pattern: {n} is the number, {n:04} pads it to four digits"));
    number_ = new QPushButton(tr("&Number all"), this);
    number_->setObjectName(QStringLiteral("numberGroups"));
    confirm_ = new QPushButton(tr("&Confirm and process"), this);
    confirm_->setObjectName(QStringLiteral("confirmGroups"));
    confirm_->setToolTip(tr("The grouping is right: merge, reconstruct and fill every artifact (Ctrl+Return)"));
    confirm_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Return));
    summary_ = new QLabel(tr("No board yet: scan one first."), this);
    summary_->setObjectName(QStringLiteral("groupingSummary"));
    summary_->setWordWrap(true);

    auto* side = new QWidget(this);
    auto* sideLayout = new QVBoxLayout(side);
    sideLayout->addWidget(summary_);
    sideLayout->addWidget(table_, 1);
    auto* edits = new QHBoxLayout;
    for (QPushButton* b : {merge_, split_, exclude_}) edits->addWidget(b);
    sideLayout->addLayout(edits);
    auto* numbering = new QHBoxLayout;
    numbering->addWidget(new QLabel(tr("Numbers:"), side));
    numbering->addWidget(pattern_, 1);
    numbering->addWidget(number_);
    sideLayout->addLayout(numbering);
    sideLayout->addWidget(confirm_);
    placeSideBySide(*this, view_, side, view_);

    connect(&model_, &GroupingModel::groupsChanged, this, &GroupingPage::redraw);
    connect(table_->selectionModel(), &QItemSelectionModel::selectionChanged, this, &GroupingPage::redrawOverlay);
    connect(merge_, &QPushButton::clicked, this, [this] {
        if (!model_.merge(selectedRows())) emit logMessage(tr("Cannot merge: %1").arg(model_.error()));
        else emit logMessage(tr("Groups merged."));
    });
    connect(exclude_, &QPushButton::clicked, this, [this] {
        const auto rows = selectedRows();
        if (rows.empty()) return;
        if (!model_.exclude(rows)) emit logMessage(tr("Cannot exclude: %1").arg(model_.error()));
        else emit logMessage(tr("%n group(s) excluded.", nullptr, static_cast<int>(rows.size())));
    });
    connect(split_, &QPushButton::toggled, this, [this](bool on) {
        lassoActive_ = on;
        lasso_.clear();
        overlay_->setLasso({});
        if (on) emit logMessage(tr("Draw around the part to split off, holding the left button."));
    });
    connect(number_, &QPushButton::clicked, this, [this] {
        if (!model_.number(pattern_->text())) emit logMessage(tr("Cannot number: %1").arg(model_.error()));
    });
    connect(confirm_, &QPushButton::clicked, this, [this] {
        if (model_.rowCount() == 0) return;
        if (model_.inventories().empty()) model_.number(pattern_->text());
        model_.confirm();
        emit confirmed();
    });
    redraw();
}

GroupingPage::~GroupingPage() { view_->remove(*cloud_); }

QString GroupingPage::pattern() const { return pattern_->text(); }
void GroupingPage::setPattern(const QString& pattern) { pattern_->setText(pattern); }

std::vector<int> GroupingPage::selectedRows() const {
    std::set<int> rows;
    for (const QModelIndex& i : table_->selectionModel()->selectedIndexes()) rows.insert(i.row());
    return {rows.begin(), rows.end()};
}

void GroupingPage::redraw() {
    const auto& board = model_.board();
    if (!board) {
        feeder_->stop();
        cloud_->clear();
    } else {
        // Points coloured by group; the others (glass, stray) dim. Positions and colours are made
        // a slice per frame with the drawing (point_feeder.h): for a board of 1.4 M points they
        // were 30-45 ms of the UI thread at once.
        const PointCloud& pts = board->points;
        auto groupOf = std::make_shared<std::vector<int>>(pts.size(), -1);
        for (const auto& g : model_.groups().groups)
            for (auto i : g.points) (*groupOf)[i] = g.id;
        std::array<double, 6> bounds{1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
        for (const auto& g : model_.groups().groups) {
            for (Eigen::Index k = 0; k < 3; ++k) {
                bounds[static_cast<std::size_t>(2 * k)] = std::min(bounds[static_cast<std::size_t>(2 * k)], double(g.bounds.min[k]));
                bounds[static_cast<std::size_t>(2 * k + 1)] = std::max(bounds[static_cast<std::size_t>(2 * k + 1)], double(g.bounds.max[k]));
            }
        }
        feeder_->feed(pts.size(), [board, groupOf](std::size_t first, std::size_t n, float* xyz, std::uint8_t* rgb) {
            for (std::size_t i = 0; i < n; ++i) {
                const Eigen::Vector3f p = board->points.position(first + i);
                const int g = (*groupOf)[first + i];
                const Rgb c = g < 0 ? Rgb{70, 75, 85} : groupColour(g);
                xyz[3 * i] = p.x();
                xyz[3 * i + 1] = p.y();
                xyz[3 * i + 2] = p.z();
                rgb[3 * i] = c.r;
                rgb[3 * i + 1] = c.g;
                rgb[3 * i + 2] = c.b;
            }
        });
        const auto& gr = model_.groups();
        int flagged = 0;
        for (const auto& g : gr.groups) flagged += g.flagged();
        summary_->setText(tr("%1 groups found in %L2 points; %3 flagged for a look (red). %L4 glass and %L5 stray points left out.")
                              .arg(gr.groups.size())
                              .arg(pts.size())
                              .arg(flagged)
                              .arg(gr.glassPoints)
                              .arg(gr.strayPoints));
        view_->setStandardView(StandardView::Top);
        if (!model_.groups().groups.empty()) view_->resetCamera(bounds);  // every group, not the first slice drawn
    }
    table_->resizeColumnsToContents();  // headers and numbers shown whole
    redrawOverlay();
}

void GroupingPage::redrawOverlay() {
    std::vector<OverlayBox> boxes;
    const auto rows = selectedRows();
    for (const auto& g : model_.groups().groups) {
        OverlayBox b;
        b.x0 = g.bounds.min.x() - 1;
        b.y0 = g.bounds.min.y() - 1;
        b.x1 = g.bounds.max.x() + 1;
        b.y1 = g.bounds.max.y() + 1;
        b.text = std::to_string(g.id + 1);
        const bool selected = std::find(rows.begin(), rows.end(), g.id) != rows.end();
        b.colour = selected ? Rgb{255, 255, 255} : g.flagged() ? Rgb{240, 60, 40} : Rgb{150, 200, 255};
        boxes.push_back(b);
    }
    overlay_->setBoxes(boxes);
}

bool GroupingPage::eventFilter(QObject* watched, QEvent* event) {
    if (watched != view_) return QWidget::eventFilter(watched, event);
    auto* me = dynamic_cast<QMouseEvent*>(event);
    if (!me || (me->button() != Qt::LeftButton && !(me->buttons() & Qt::LeftButton))) return false;
    const QPoint pixel = me->position().toPoint();
    if (lassoActive_) {
        if (event->type() == QEvent::MouseButtonPress) lasso_.clear();
        if (event->type() == QEvent::MouseButtonPress || event->type() == QEvent::MouseMove) {
            if (auto p = view_->groundPoint(pixel)) lasso_.push_back({(*p)[0], (*p)[1]});
            overlay_->setLasso(lasso_);
            return true;
        }
        if (event->type() == QEvent::MouseButtonRelease) {
            const auto rows = selectedRows();
            std::vector<Eigen::Vector2d> polygon;
            for (const auto& p : lasso_) polygon.emplace_back(p[0], p[1]);
            int group = rows.size() == 1 ? rows.front() : -1;
            if (group < 0 && !polygon.empty()) {
                // No group chosen: the one under the lasso's start.
                group = model_.groupAt(polygon.front().x(), polygon.front().y());
            }
            if (group < 0) emit logMessage(tr("Select the group to split first."));
            else if (!model_.split(group, polygon)) emit logMessage(tr("Cannot split: %1").arg(model_.error()));
            else emit logMessage(tr("Group %1 split in two.").arg(group + 1));
            lasso_.clear();
            overlay_->setLasso({});
            split_->setChecked(false);
            return true;
        }
        return false;
    }
    if (event->type() == QEvent::MouseButtonDblClick || (event->type() == QEvent::MouseButtonPress && (me->modifiers() & Qt::ControlModifier))) {
        if (auto p = view_->groundPoint(pixel)) {
            const int g = model_.groupAt((*p)[0], (*p)[1]);
            if (g >= 0) {
                const auto flags = (me->modifiers() & Qt::ControlModifier) ? QItemSelectionModel::Toggle : QItemSelectionModel::ClearAndSelect;
                table_->selectionModel()->select(model_.index(g, 0), flags | QItemSelectionModel::Rows);
            }
        }
        return true;
    }
    return false;
}

}  // namespace lithoscan::ui
