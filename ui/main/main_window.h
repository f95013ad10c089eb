// The main window (issue 15, "The main window"): a page per step of the seed paper's procedure
// (scan, grouping, processing, catalogue, inspection, annotation), a status bar with the
// gantry's state, and a log of what happened in plain words. It wires the pages to one another
// (a finished scan opens its grouping, a confirmed grouping starts processing, a stored
// artifact appears in the catalogue) and keeps the window state, recent catalogues and the last
// ports in QSettings.
#pragma once

#include <QMainWindow>
#include <QString>

class QLabel;
class QListWidget;
class QMenu;
class QPlainTextEdit;
class QStackedWidget;

namespace lithoscan::ui {

class AnnotationPage;
class CatalogueModel;
class CataloguePage;
class GroupingModel;
class GroupingPage;
class InspectionPage;
class ProcessingPage;
class ProcessingQueue;
class ScanController;
class ScanPage;

struct MainWindowOptions {
    QString workFolder;   // sessions, artifacts, the demo board
    QString catalogue;    // opened at the start (made if missing)
    bool demo = false;    // lithoscan --demo: connect the demo gantry, calibrate and scan at once
    int demoArtifacts = 6;
};

class MainWindow : public QMainWindow {
    Q_OBJECT

public:
    enum Page { ScanStep, GroupingStep, ProcessingStep, CatalogueStep, InspectionStep, AnnotationStep };
    explicit MainWindow(const MainWindowOptions& options, QWidget* parent = nullptr);
    ~MainWindow() override;

    void showPage(Page page);
    Page currentPage() const;
    QWidget* page(Page page) const;

    ScanController& scan() { return *scan_; }
    GroupingModel& grouping() { return *grouping_; }
    ProcessingQueue& processing() { return *queue_; }
    CatalogueModel& catalogue() { return *catalogueModel_; }
    AnnotationPage& annotation() { return *annotationPage_; }
    InspectionPage& inspection() { return *inspectionPage_; }
    CataloguePage& cataloguePage() { return *cataloguePage_; }

public slots:
    void log(const QString& line);

protected:
    void closeEvent(QCloseEvent* event) override;

private:
    void buildMenus();
    void startProcessing();
    void offerResume();
    void rememberCatalogue(const QString& location);
    void updateRecent();

    MainWindowOptions options_;
    ScanController* scan_;
    GroupingModel* grouping_;
    ProcessingQueue* queue_;
    CatalogueModel* catalogueModel_;
    ScanPage* scanPage_;
    GroupingPage* groupingPage_;
    ProcessingPage* processingPage_;
    CataloguePage* cataloguePage_;
    InspectionPage* inspectionPage_;
    AnnotationPage* annotationPage_;
    QListWidget* nav_;
    QStackedWidget* stack_;
    QPlainTextEdit* log_;
    QLabel* connection_;
    QMenu* recent_;
    bool demoStarted_ = false;
};

}  // namespace lithoscan::ui
