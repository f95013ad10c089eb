// The catalogue page (catalogue_page.h).
#include "pages/catalogue_page.h"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSortFilterProxyModel>
#include <QTableView>
#include <QVBoxLayout>

#include <set>

#include "base/error.h"
#include "catalogue/catalogue_transfer.h"
#include "controllers/catalogue_model.h"

namespace lithoscan::ui {

CataloguePage::CataloguePage(CatalogueModel& model, QWidget* parent) : QWidget(parent), model_(model) {
    setObjectName(QStringLiteral("cataloguePage"));
    location_ = new QLineEdit(this);
    location_->setObjectName(QStringLiteral("catalogueLocation"));
    location_->setPlaceholderText(tr("a .lithocat file, or postgresql://user@host/database"));
    open_ = new QPushButton(tr("&Open"), this);
    open_->setObjectName(QStringLiteral("openCatalogue"));
    create_ = new QPushButton(tr("&New..."), this);
    create_->setObjectName(QStringLiteral("newCatalogue"));
    search_ = new QLineEdit(this);
    search_->setObjectName(QStringLiteral("catalogueSearch"));
    search_->setPlaceholderText(tr("Search every column"));
    search_->setClearButtonEnabled(true);
    filters_ = new QLineEdit(this);
    filters_->setObjectName(QStringLiteral("catalogueFilters"));
    filters_->setPlaceholderText(tr("Filters: material=flint; site~abri (any field, ~ for a part)"));
    filters_->setClearButtonEnabled(true);
    proxy_ = new QSortFilterProxyModel(this);
    proxy_->setSourceModel(&model_);
    proxy_->setFilterKeyColumn(-1);
    proxy_->setFilterCaseSensitivity(Qt::CaseInsensitive);
    table_ = new QTableView(this);
    table_->setObjectName(QStringLiteral("catalogueTable"));
    table_->setModel(proxy_);
    table_->setSortingEnabled(true);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setEditTriggers(QAbstractItemView::EditKeyPressed | QAbstractItemView::SelectedClicked);
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->verticalHeader()->setDefaultSectionSize(68);
    table_->verticalHeader()->hide();
    table_->setIconSize(QSize(64, 64));
    inspect_ = new QPushButton(tr("&Inspect"), this);
    inspect_->setObjectName(QStringLiteral("inspectArtifact"));
    inspect_->setToolTip(tr("Open the selected artifact on the Inspection page (Return or a double click)"));
    annotate_ = new QPushButton(tr("&Annotate"), this);
    annotate_->setObjectName(QStringLiteral("annotateSelected"));
    export_ = new QPushButton(tr("&Export selection..."), this);
    export_->setObjectName(QStringLiteral("exportSelection"));
    export_->setToolTip(tr("Write the selected artifacts (or all shown) into a folder with an index"));
    summary_ = new QLabel(this);
    summary_->setObjectName(QStringLiteral("catalogueSummary"));

    auto* top = new QHBoxLayout;
    top->addWidget(new QLabel(tr("Catalogue:"), this));
    top->addWidget(location_, 1);
    top->addWidget(open_);
    top->addWidget(create_);
    auto* search = new QHBoxLayout;
    search->addWidget(search_, 1);
    search->addWidget(filters_, 1);
    auto* bottom = new QHBoxLayout;
    bottom->addWidget(summary_, 1);
    for (QPushButton* b : {inspect_, annotate_, export_}) bottom->addWidget(b);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(top);
    layout->addLayout(search);
    layout->addWidget(table_, 1);
    layout->addLayout(bottom);

    auto updateSummary = [this] {
        summary_->setText(model_.isOpen() ? tr("%1 of %2 artifacts shown").arg(proxy_->rowCount()).arg(model_.rowCount()) : tr("No catalogue open"));
    };
    connect(proxy_, &QAbstractItemModel::modelReset, this, updateSummary);
    connect(proxy_, &QAbstractItemModel::layoutChanged, this, updateSummary);
    connect(proxy_, &QAbstractItemModel::rowsInserted, this, updateSummary);
    connect(proxy_, &QAbstractItemModel::rowsRemoved, this, updateSummary);
    connect(search_, &QLineEdit::textChanged, proxy_, [this, updateSummary](const QString& t) {
        proxy_->setFilterFixedString(t);
        updateSummary();
    });
    connect(filters_, &QLineEdit::editingFinished, this, [this] {
        if (!model_.setFilters(filters_->text().split(QLatin1Char(';'), Qt::SkipEmptyParts)))
            emit logMessage(model_.error());
    });
    connect(open_, &QPushButton::clicked, this, [this] {
        QString loc = location_->text().trimmed();
        if (loc.isEmpty()) loc = QFileDialog::getOpenFileName(this, tr("Open a catalogue"), QString(), tr("Catalogues (*.lithocat)"));
        if (!loc.isEmpty()) openLocation(loc);
    });
    connect(create_, &QPushButton::clicked, this, [this] {
        const QString loc = QFileDialog::getSaveFileName(this, tr("New catalogue"), QString(), tr("Catalogues (*.lithocat)"));
        if (!loc.isEmpty()) openLocation(loc.endsWith(QLatin1String(".lithocat")) ? loc : loc + QStringLiteral(".lithocat"), true);
    });
    connect(inspect_, &QPushButton::clicked, this, [this] {
        if (const qint64 id = selectedArtifact()) emit inspectRequested(id);
    });
    connect(annotate_, &QPushButton::clicked, this, [this] {
        if (const qint64 id = selectedArtifact()) emit annotateRequested(id);
    });
    connect(table_, &QTableView::doubleClicked, this, [this](const QModelIndex& i) {
        if (i.column() == CatalogueModel::Thumbnail || !(i.flags() & Qt::ItemIsEditable))
            emit inspectRequested(i.data(CatalogueModel::ArtifactIdRole).toLongLong());
    });
    connect(table_, &QTableView::activated, this, [this](const QModelIndex& i) { emit inspectRequested(i.data(CatalogueModel::ArtifactIdRole).toLongLong()); });
    connect(export_, &QPushButton::clicked, this, [this] {
        const QString folder = QFileDialog::getExistingDirectory(this, tr("Export into a folder"));
        if (!folder.isEmpty()) exportSelection(folder);
    });
    connect(&model_, &CatalogueModel::problem, this, &CataloguePage::logMessage);
    updateSummary();
}

bool CataloguePage::openLocation(const QString& location, bool create) {
    if (!model_.open(location, create)) {
        emit logMessage(tr("Cannot open the catalogue %1: %2").arg(location, model_.error()));
        return false;
    }
    location_->setText(location);
    table_->resizeColumnsToContents();
    emit logMessage(tr("Catalogue %1 open: %n artifact(s).", nullptr, model_.rowCount()).arg(location));
    emit catalogueOpened(location);
    return true;
}

qint64 CataloguePage::selectedArtifact() const {
    const QModelIndexList rows = table_->selectionModel()->selectedRows();
    const QModelIndex i = rows.isEmpty() ? table_->currentIndex() : rows.front();
    return i.isValid() ? i.data(CatalogueModel::ArtifactIdRole).toLongLong() : 0;
}

void CataloguePage::selectArtifact(qint64 id) {
    const int row = model_.rowOf(id);
    if (row < 0) return;
    const QModelIndex i = proxy_->mapFromSource(model_.index(row, CatalogueModel::Inventory));
    table_->selectionModel()->select(i, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    table_->setCurrentIndex(i);
}

bool CataloguePage::exportSelection(const QString& folder, const QString& format) {
    if (!model_.catalogue()) return false;
    std::set<int> rows;
    for (const QModelIndex& i : table_->selectionModel()->selectedRows()) rows.insert(proxy_->mapToSource(i).row());
    if (rows.empty())
        for (int r = 0; r < proxy_->rowCount(); ++r) rows.insert(proxy_->mapToSource(proxy_->index(r, 0)).row());
    std::vector<cat::ArtifactRow> chosen;
    for (int r : rows) chosen.push_back(model_.artifact(r));
    try {
        const cat::FolderExportReport rep = cat::exportArtifacts(*model_.catalogue(), chosen, folder.toStdString(), format.toStdString());
        emit logMessage(tr("Exported %1 artifacts (%2 meshes) into %3 with index.csv and index.json.").arg(rep.artifacts).arg(rep.meshes).arg(folder));
        return true;
    } catch (const Error& e) {
        emit logMessage(tr("Export failed: %1").arg(QString::fromStdString(e.what())));
        return false;
    }
}

}  // namespace lithoscan::ui
