// The processing page (processing_page.h).
#include "pages/processing_page.h"

#include <QApplication>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QStyledItemDelegate>
#include <QTableView>
#include <QVBoxLayout>

#include "controllers/processing_queue.h"

namespace lithoscan::ui {

namespace {

// Draws the progress column as a progress bar.
class ProgressDelegate : public QStyledItemDelegate {
public:
    using QStyledItemDelegate::QStyledItemDelegate;
    void paint(QPainter* painter, const QStyleOptionViewItem& option, const QModelIndex& index) const override {
        QStyleOptionProgressBar bar;
        bar.rect = option.rect.adjusted(2, 3, -2, -3);
        bar.minimum = 0;
        bar.maximum = 100;
        bar.progress = index.data(ProcessingQueue::ProgressRole).toInt();
        bar.text = index.data().toString();
        bar.textVisible = true;
        QApplication::style()->drawControl(QStyle::CE_ProgressBar, &bar, painter);
    }
};

}  // namespace

ProcessingPage::ProcessingPage(ProcessingQueue& queue, QWidget* parent) : QWidget(parent), queue_(queue) {
    setObjectName(QStringLiteral("processingPage"));
    summary_ = new QLabel(tr("Nothing to process yet: confirm a grouping first."), this);
    summary_->setObjectName(QStringLiteral("processingSummary"));
    table_ = new QTableView(this);
    table_->setObjectName(QStringLiteral("processingTable"));
    table_->setModel(&queue_);
    table_->setItemDelegateForColumn(ProcessingQueue::Progress, new ProgressDelegate(table_));
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->horizontalHeader()->resizeSection(ProcessingQueue::Progress, 180);
    table_->verticalHeader()->hide();
    cancel_ = new QPushButton(tr("&Cancel selected"), this);
    cancel_->setObjectName(QStringLiteral("cancelArtifact"));
    cancel_->setToolTip(tr("Stop the selected artifacts; the others go on"));
    cancelAll_ = new QPushButton(tr("Cancel &all"), this);
    cancelAll_->setObjectName(QStringLiteral("cancelAll"));
    cancelAll_->setToolTip(tr("Stop every artifact; those stored already stay in the catalogue"));
    auto* buttons = new QHBoxLayout;
    buttons->addStretch();
    buttons->addWidget(cancel_);
    buttons->addWidget(cancelAll_);
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(summary_);
    layout->addWidget(table_, 1);
    layout->addLayout(buttons);

    connect(cancel_, &QPushButton::clicked, this, [this] {
        for (const QModelIndex& i : table_->selectionModel()->selectedRows()) queue_.cancel(i.row());
    });
    connect(cancelAll_, &QPushButton::clicked, &queue_, &ProcessingQueue::cancelAll);
    connect(&queue_, &QAbstractItemModel::modelReset, this, [this] {
        summary_->setText(tr("Processing %1 artifacts into %2; each is stored in the catalogue as it finishes.")
                              .arg(queue_.rowCount())
                              .arg(queue_.outputFolder()));
    });
    connect(&queue_, &ProcessingQueue::finished, this, [this](int done, int failed, int cancelled) {
        summary_->setText(tr("Done: %1 artifacts stored, %2 failed, %3 cancelled. Open them on the Catalogue page.")
                              .arg(done)
                              .arg(failed)
                              .arg(cancelled));
    });
}

}  // namespace lithoscan::ui
