// The main window (main_window.h).
#include "main/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDebug>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QSettings>
#include <QSplitter>
#include <QStackedWidget>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTimer>

#include "controllers/catalogue_model.h"
#include "controllers/grouping_model.h"
#include "controllers/processing_queue.h"
#include "controllers/scan_controller.h"
#include "pages/annotation_page.h"
#include "pages/catalogue_page.h"
#include "pages/grouping_page.h"
#include "pages/inspection_page.h"
#include "pages/processing_page.h"
#include "pages/scan_page.h"
#include "viewport/vtk_viewport.h"

namespace lithoscan::ui {

MainWindow::MainWindow(const MainWindowOptions& options, QWidget* parent) : QMainWindow(parent), options_(options) {
    setObjectName(QStringLiteral("mainWindow"));
    setWindowTitle(tr("Lithoscan"));
    QDir().mkpath(options_.workFolder);

    scan_ = new ScanController(this);
    ScanSettings s;
    s.workFolder = options_.workFolder;
    s.demoArtifacts = options_.demoArtifacts;
    scan_->setSettings(s);
    grouping_ = new GroupingModel(this);
    queue_ = new ProcessingQueue(this);
    catalogueModel_ = new CatalogueModel(this);
    catalogueModel_->setThumbnailCache(QStandardPaths::writableLocation(QStandardPaths::CacheLocation) + QStringLiteral("/thumbnails"));

    scanPage_ = new ScanPage(*scan_, this);
    groupingPage_ = new GroupingPage(*grouping_, this);
    processingPage_ = new ProcessingPage(*queue_, this);
    cataloguePage_ = new CataloguePage(*catalogueModel_, this);
    inspectionPage_ = new InspectionPage(*catalogueModel_, this);
    annotationPage_ = new AnnotationPage(*catalogueModel_, this);

    stack_ = new QStackedWidget(this);
    nav_ = new QListWidget(this);
    nav_->setObjectName(QStringLiteral("pageList"));
    nav_->setFixedWidth(nav_->fontMetrics().horizontalAdvance(QStringLiteral("6  Annotation")) + 40);
    const std::pair<QWidget*, QString> pages[] = {{scanPage_, tr("1  Scan session")},     {groupingPage_, tr("2  Grouping")},
                                                  {processingPage_, tr("3  Processing")}, {cataloguePage_, tr("4  Catalogue")},
                                                  {inspectionPage_, tr("5  Inspection")}, {annotationPage_, tr("6  Annotation")}};
    int index = 0;
    for (const auto& [w, title] : pages) {
        stack_->addWidget(w);
        auto* item = new QListWidgetItem(title, nav_);
        item->setToolTip(tr("Ctrl+%1").arg(++index));
    }
    connect(nav_, &QListWidget::currentRowChanged, stack_, &QStackedWidget::setCurrentIndex);
    auto* central = new QWidget(this);
    auto* row = new QHBoxLayout(central);
    row->setContentsMargins(0, 0, 0, 0);
    row->addWidget(nav_);
    row->addWidget(stack_, 1);
    setCentralWidget(central);

    log_ = new QPlainTextEdit(this);
    log_->setObjectName(QStringLiteral("log"));
    log_->setReadOnly(true);
    log_->setMaximumBlockCount(5000);
    auto* dock = new QDockWidget(tr("Log"), this);
    dock->setObjectName(QStringLiteral("logDock"));
    dock->setWidget(log_);
    addDockWidget(Qt::BottomDockWidgetArea, dock);
    resizeDocks({dock}, {140}, Qt::Vertical);
    connection_ = new QLabel(ScanController::stateName(scan_->state()), this);
    connection_->setObjectName(QStringLiteral("connectionState"));
    statusBar()->addPermanentWidget(connection_);

    buildMenus();

    // The steps lead from one to the next.
    connect(scan_, &ScanController::logMessage, this, &MainWindow::log);
    connect(scan_, &ScanController::stateChanged, this, [this](ScanController::State st) {
        connection_->setText(tr("Gantry: %1").arg(ScanController::stateName(st)));
        if (options_.demo && !demoStarted_ && st == ScanController::State::Connected) {
            demoStarted_ = true;
            scanPage_->applySettings();
            scan_->calibrate();
        }
    });
    connect(scan_, &ScanController::calibrationFinished, this, [this](bool, const QStringList&) {
        if (options_.demo && scan_->sessionFolder().isEmpty()) {
            scanPage_->applySettings();
            scan_->startScan();
        }
    });
    connect(scan_, &ScanController::problem, this, [this](const QString& message, const QString& whatToDo) {
        log(message + QLatin1Char(' ') + whatToDo);
        statusBar()->showMessage(message, 15000);
        // A box only when the session has stopped and waits for the curator; a link that the
        // session recovers by itself is in the log and the status bar. Never modal-blocking.
        const auto st = scan_->state();
        if (options_.demo || (st != ScanController::State::Failed && st != ScanController::State::Stopped)) return;
        auto* box = new QMessageBox(QMessageBox::Warning, tr("Scan session"), message + QStringLiteral("\n\n") + whatToDo,
                                    QMessageBox::Ok, this);
        box->setObjectName(QStringLiteral("scanProblem"));
        box->setAttribute(Qt::WA_DeleteOnClose);
        box->open();
    });
    connect(scan_, &ScanController::scanFinished, this, [this](const QString& folder) {
        log(tr("Grouping the board's points into artifacts..."));
        grouping_->loadSession(folder);
    });
    connect(grouping_, &GroupingModel::loaded, this, [this] {
        log(tr("%1 artifacts found on the board: check the grouping, then confirm.").arg(grouping_->rowCount()));
        showPage(GroupingStep);
    });
    connect(grouping_, &GroupingModel::failed, this, [this](const QString& m) { log(tr("The board could not be grouped: %1").arg(m)); });
    connect(groupingPage_, &GroupingPage::logMessage, this, &MainWindow::log);
    connect(groupingPage_, &GroupingPage::confirmed, this, &MainWindow::startProcessing);
    connect(queue_, &ProcessingQueue::logMessage, this, &MainWindow::log);
    connect(queue_, &ProcessingQueue::artifactFinished, this, [this](int, bool ok, const QString&) {
        if (ok) catalogueModel_->refresh();
    });
    connect(queue_, &ProcessingQueue::finished, this, [this](int, int, int) { catalogueModel_->refresh(); });
    connect(cataloguePage_, &CataloguePage::logMessage, this, &MainWindow::log);
    connect(cataloguePage_, &CataloguePage::catalogueOpened, this, &MainWindow::rememberCatalogue);
    connect(cataloguePage_, &CataloguePage::inspectRequested, this, [this](qint64 id) {
        inspectionPage_->showArtifact(id);
        showPage(InspectionStep);
    });
    auto annotate = [this](qint64 id) {
        annotationPage_->showArtifact(id);
        showPage(AnnotationStep);
    };
    connect(cataloguePage_, &CataloguePage::annotateRequested, this, annotate);
    connect(inspectionPage_, &InspectionPage::annotateRequested, this, annotate);
    connect(inspectionPage_, &InspectionPage::logMessage, this, &MainWindow::log);
    connect(annotationPage_, &AnnotationPage::logMessage, this, &MainWindow::log);

    QSettings settings;
    restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
    restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
    if (!options_.demo) scanPage_->setPorts(settings.value(QStringLiteral("gantry/motion")).toString(), settings.value(QStringLiteral("gantry/sensors")).toString());
    groupingPage_->setPattern(settings.value(QStringLiteral("grouping/pattern"), QStringLiteral("2026-LS-{n:04}")).toString());
    if (!options_.catalogue.isEmpty()) {
        const bool create = !options_.catalogue.contains(QLatin1String("://")) && !QFileInfo::exists(options_.catalogue);
        cataloguePage_->openLocation(options_.catalogue, create);
    }
    showPage(ScanStep);
    // Every page's viewport makes its GL context and VTK's resources now, while the gantry
    // connects, not when its page is first shown (100-250 ms each on a software renderer).
    QTimer::singleShot(0, this, [this] {
        for (VtkViewport* view : findChildren<VtkViewport*>()) view->prepare();
    });
    log(tr("Lithoscan is ready. Work folder: %1").arg(options_.workFolder));
    if (options_.demo) {
        log(tr("Demo: the built-in gantry simulator connects, calibrates on its spheres and scans a board of %1 synthetic tools.")
                .arg(options_.demoArtifacts));
        QTimer::singleShot(0, this, [this] { scan_->connectGantry(); });
    } else {
        QTimer::singleShot(0, this, &MainWindow::offerResume);
    }
}

MainWindow::~MainWindow() = default;

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* open = file->addAction(tr("&Open catalogue..."), this, [this] {
        showPage(CatalogueStep);
        cataloguePage_->findChild<QWidget*>(QStringLiteral("openCatalogue"))->setFocus();
    });
    open->setShortcut(QKeySequence::Open);
    recent_ = file->addMenu(tr("Open &recent"));
    updateRecent();
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu* go = menuBar()->addMenu(tr("&Go"));
    const QString names[] = {tr("Scan session"), tr("Grouping"), tr("Processing"), tr("Catalogue"), tr("Inspection"), tr("Annotation")};
    for (int k = 0; k < 6; ++k) {
        QAction* a = go->addAction(names[k], this, [this, k] { showPage(static_cast<Page>(k)); });
        a->setShortcut(QKeySequence(Qt::CTRL | static_cast<Qt::Key>(Qt::Key_1 + k)));
    }
    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&About Lithoscan"), this, [this] {
        QMessageBox::about(this, tr("About Lithoscan"),
                           tr("<h3>Lithoscan %1</h3><p>Measured, annotated 3D models of stone tools from a four-head laser "
                              "gantry.</p><p>After <i>3D Surface Reconstruction of Stone Tools by Using Four-Directional "
                              "Measurement Machine</i>: the four views merged, Gopi's triangulation with layer slicing for "
                              "sharp edges, hole filling.</p><p>Qt %2, VTK, OpenMesh, Eigen, nanoflann, oneTBB.</p>")
                               .arg(QApplication::applicationVersion(), QString::fromLatin1(qVersion())));
    });
    help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
}

void MainWindow::showPage(Page page) {
    nav_->setCurrentRow(static_cast<int>(page));
    stack_->setCurrentIndex(static_cast<int>(page));
}

MainWindow::Page MainWindow::currentPage() const { return static_cast<Page>(stack_->currentIndex()); }
QWidget* MainWindow::page(Page page) const { return stack_->widget(static_cast<int>(page)); }

void MainWindow::log(const QString& line) {
    qInfo().noquote() << "lithoscan:" << line;  // the same on the console, for a terminal or a bug report
    log_->appendPlainText(QDateTime::currentDateTime().toString(QStringLiteral("HH:mm:ss  ")) + line);
}

void MainWindow::startProcessing() {
    if (queue_->running()) {
        log(tr("Processing is still running; wait for it or cancel it."));
        return;
    }
    if (!grouping_->board()) return;
    pipeline::SessionProcessing job;
    job.session = grouping_->sessionFolder().toStdString();
    job.out = (QDir(options_.workFolder).filePath(QStringLiteral("artifacts/")) + QFileInfo(grouping_->sessionFolder()).fileName()).toStdString();
    job.catalogue = catalogueModel_->location().toStdString();
    job.inventories = grouping_->inventories();
    job.collection = options_.demo ? "demo" : "";
    QSettings().setValue(QStringLiteral("grouping/pattern"), groupingPage_->pattern());
    queue_->start(std::move(job), grouping_->board(), grouping_->groups());
    showPage(ProcessingStep);
}

void MainWindow::offerResume() {
    const QStringList open = ScanController::unfinishedSessions(options_.workFolder);
    if (open.isEmpty()) return;
    const auto answer = QMessageBox::question(this, tr("Unfinished scan"),
                                              tr("The scan session %1 did not finish (Lithoscan was closed or stopped during it). "
                                                 "Resume it from its journal? Connect the gantry first.")
                                                  .arg(open.front()));
    if (answer == QMessageBox::Yes) {
        log(tr("Connect the gantry, then press Resume to continue %1.").arg(open.front()));
        scan_->resumeSessionLater(open.front());
    }
}

void MainWindow::rememberCatalogue(const QString& location) {
    QSettings settings;
    QStringList recent = settings.value(QStringLiteral("catalogue/recent")).toStringList();
    recent.removeAll(location);
    recent.prepend(location);
    while (recent.size() > 8) recent.removeLast();
    settings.setValue(QStringLiteral("catalogue/recent"), recent);
    updateRecent();
}

void MainWindow::updateRecent() {
    recent_->clear();
    for (const QString& loc : QSettings().value(QStringLiteral("catalogue/recent")).toStringList()) {
        recent_->addAction(loc, this, [this, loc] {
            cataloguePage_->openLocation(loc);
            showPage(CatalogueStep);
        });
    }
    recent_->setEnabled(!recent_->isEmpty());
}

void MainWindow::closeEvent(QCloseEvent* event) {
    QSettings settings;
    settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
    settings.setValue(QStringLiteral("window/state"), saveState());
    if (!options_.demo) {
        settings.setValue(QStringLiteral("gantry/motion"), scan_->settings().motionPort);
        settings.setValue(QStringLiteral("gantry/sensors"), scan_->settings().sensorsPort);
    }
    if (queue_->running()) queue_->cancelAll();
    QMainWindow::closeEvent(event);
}

}  // namespace lithoscan::ui
