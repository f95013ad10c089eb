// The catalogue page (issue 15, "Catalogue"): open or create a catalogue (a .lithocat file or a
// PostgreSQL URL), a table with thumbnails, a search over every column and filters on any
// field, metadata edited in place, open in inspection or annotation, export a selection.
#pragma once

#include <QWidget>

class QLabel;
class QLineEdit;
class QPushButton;
class QSortFilterProxyModel;
class QTableView;

namespace lithoscan::ui {

class CatalogueModel;

class CataloguePage : public QWidget {
    Q_OBJECT

public:
    CataloguePage(CatalogueModel& model, QWidget* parent = nullptr);
    QTableView* table() const { return table_; }
    qint64 selectedArtifact() const;  // 0: none
    void selectArtifact(qint64 id);

public slots:
    bool openLocation(const QString& location, bool create = false);
    bool exportSelection(const QString& folder, const QString& format = QStringLiteral(".ply"));

signals:
    void inspectRequested(qint64 artifactId);
    void annotateRequested(qint64 artifactId);
    void logMessage(const QString& line);
    void catalogueOpened(const QString& location);

private:
    CatalogueModel& model_;
    QSortFilterProxyModel* proxy_;
    QTableView* table_;
    QLineEdit *search_, *filters_, *location_;
    QPushButton *open_, *create_, *inspect_, *annotate_, *export_;
    QLabel* summary_;
};

}  // namespace lithoscan::ui
