// The end-to-end GUI test (issue 15, "Done means"): the real main window with the demo gantry,
// driven through every page by the widgets' object names as a user would click: the demo
// connects the simulator, calibrates on its spheres and scans a board of three tools; the
// grouping is numbered and confirmed; processing stores every artifact in the catalogue; an
// artifact is opened in inspection and exported; a scar is painted, undone, redone and saved;
// the export's PLY carries the label. Each page's viewport must have rendered (not blank, the
// expected colours present), and its screenshot is kept for docs/user-guide.md.
#include <QAbstractItemModel>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QToolButton>

#include <algorithm>
#include <filesystem>

#include "catalogue/catalogue.h"
#include "controllers/annotation_document.h"
#include "controllers/catalogue_model.h"
#include "controllers/grouping_model.h"
#include "controllers/processing_queue.h"
#include "controllers/scan_controller.h"
#include "io/mesh_io.h"
#include "main/main_window.h"
#include "pages/annotation_page.h"
#include "pages/catalogue_page.h"
#include "pages/inspection_page.h"
#include "viewport/colour.h"
#include "viewport/vtk_viewport.h"

using namespace lithoscan;
using namespace lithoscan::ui;

namespace {

// Pixels whose colour is within `tol` of `c`.
qsizetype countNear(const QImage& image, ui::Rgb c, int tol = 30) {
    const QImage img = image.convertToFormat(QImage::Format_RGB32);
    qsizetype n = 0;
    for (int y = 0; y < img.height(); ++y) {
        const auto* row = reinterpret_cast<const QRgb*>(img.constScanLine(y));
        for (int x = 0; x < img.width(); ++x)
            n += std::abs(qRed(row[x]) - c.r) <= tol && std::abs(qGreen(row[x]) - c.g) <= tol && std::abs(qBlue(row[x]) - c.b) <= tol;
    }
    return n;
}

// Distinct colours (quantised to 4 bits a channel): a blank frame has one or two.
int colourCount(const QImage& image) {
    const QImage img = image.convertToFormat(QImage::Format_RGB32);
    std::vector<bool> seen(4096, false);
    int n = 0;
    for (int y = 0; y < img.height(); y += 2) {
        const auto* row = reinterpret_cast<const QRgb*>(img.constScanLine(y));
        for (int x = 0; x < img.width(); x += 2) {
            const int key = ((qRed(row[x]) >> 4) << 8) | ((qGreen(row[x]) >> 4) << 4) | (qBlue(row[x]) >> 4);
            if (!seen[static_cast<std::size_t>(key)]) seen[static_cast<std::size_t>(key)] = true, ++n;
        }
    }
    return n;
}

template <class T>
T* child(QWidget& w, const char* name) {
    T* c = w.findChild<T*>(QLatin1String(name));
    if (!c) qFatal("no widget named %s", name);
    return c;
}

}  // namespace

class GuiSession : public QObject {
    Q_OBJECT

    QTemporaryDir dir_;
    QString shots_;

    void keep(QWidget& window, const char* name) {
        QCoreApplication::processEvents();
        // The viewports are native GL windows, which QWidget::grab() leaves empty.
        ui::grabWithViewports(&window).save(QDir(shots_).filePath(QLatin1String(name) + QStringLiteral(".png")));
    }

private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        shots_ = QStringLiteral(LITHOSCAN_GUI_SCREENSHOTS);
        QDir().mkpath(shots_);
    }

    void wholeSession() {
        MainWindowOptions o;
        o.workFolder = dir_.filePath(QStringLiteral("work"));
        o.catalogue = dir_.filePath(QStringLiteral("test.lithocat"));
        o.demo = true;
        // Three tools keep the test short; LITHOSCAN_GUI_ARTIFACTS=8 makes the user guide's screenshots.
        const int artifacts = qEnvironmentVariableIsSet("LITHOSCAN_GUI_ARTIFACTS") ? qEnvironmentVariableIntValue("LITHOSCAN_GUI_ARTIFACTS") : 3;
        o.demoArtifacts = artifacts;
        MainWindow w(o);
        w.resize(1400, 860);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));

        // 1. Scan: the demo connects, calibrates and scans by itself; points stream in.
        ScanController& scan = w.scan();
        // The board's scan (after the calibration's), with points on screen.
        QTRY_VERIFY_WITH_TIMEOUT(scan.calibrated() && !scan.sessionFolder().isEmpty() && scan.pointsTaken() > 20000, 240000);
        QTest::qWait(300);
        VtkViewport* scanView = w.page(MainWindow::ScanStep)->findChild<VtkViewport*>(QStringLiteral("scanViewport"));
        QVERIFY(scanView);
        const QImage scanFrame = scanView->grab();
        QVERIFY2(colourCount(scanFrame) >= 3, "the scan viewport is blank");
        int headsSeen = 0;
        for (Head h : {Head::A, Head::B, Head::C, Head::D}) headsSeen += countNear(scanFrame, headColour(h), 40) > 20;
        QVERIFY2(headsSeen >= 2, "the streaming points do not show the heads' colours");
        QVERIFY(!child<QLabel>(w, "residuals")->text().contains(QLatin1String("Not calibrated")));
        keep(w, "scan");

        // 2. Grouping: three groups, numbered and confirmed.
        QTRY_VERIFY_WITH_TIMEOUT(w.currentPage() == MainWindow::GroupingStep && w.grouping().rowCount() > 0, 400000);
        QCOMPARE(w.grouping().rowCount(), artifacts);
        QTest::qWait(300);
        const QImage groupingFrame = w.page(MainWindow::GroupingStep)->findChild<VtkViewport*>()->grab();
        QVERIFY2(colourCount(groupingFrame) >= 4, "the grouping viewport is blank");
        child<QLineEdit>(w, "numberingPattern")->setText(QStringLiteral("GUI-{n:03}"));
        QTest::mouseClick(child<QPushButton>(w, "numberGroups"), Qt::LeftButton);
        QCOMPARE(w.grouping().inventory(0), QStringLiteral("GUI-001"));
        keep(w, "grouping");
        QSignalSpy processed(&w.processing(), &ProcessingQueue::finished);
        QTest::mouseClick(child<QPushButton>(w, "confirmGroups"), Qt::LeftButton);

        // 3. Processing: every artifact stored.
        QCOMPARE(w.currentPage(), MainWindow::ProcessingStep);
        QTest::qWait(1500);
        keep(w, "processing");
        QTRY_COMPARE_WITH_TIMEOUT(processed.count(), 1, 400000);
        for (int r = 0; r < w.processing().rowCount(); ++r)
            QVERIFY2(w.processing().rowState(r) == ProcessingQueue::RowState::Done, qPrintable(w.processing().rowMessage(r)));

        // 4. Catalogue: the rows with their thumbnails.
        w.showPage(MainWindow::CatalogueStep);
        QTRY_COMPARE_WITH_TIMEOUT(w.catalogue().rowCount(), artifacts, 10000);
        // The largest artifact: the most to look at and to paint on.
        int first = 0;
        for (int r = 0; r < w.catalogue().rowCount(); ++r)
            if (w.catalogue().artifact(r).currentMesh->faces > w.catalogue().artifact(first).currentMesh->faces) first = r;
        const qint64 id = w.catalogue().artifact(first).id;
        const QString inventory = QString::fromStdString(w.catalogue().artifact(first).meta.inventory);
        QTRY_VERIFY_WITH_TIMEOUT(!w.catalogue().thumbnail(id).isNull(), 60000);
        QVERIFY(colourCount(w.catalogue().thumbnail(id)) > 4);
        child<QLineEdit>(w, "catalogueSearch")->setText(QStringLiteral("GUI-00"));
        QCOMPARE(child<QTableView>(w, "catalogueTable")->model()->rowCount(), std::min(artifacts, 9));
        child<QLineEdit>(w, "catalogueSearch")->setText(inventory);
        QCOMPARE(child<QTableView>(w, "catalogueTable")->model()->rowCount(), 1);
        child<QLineEdit>(w, "catalogueSearch")->clear();
        QTest::qWait(200);
        for (int r = 0; r < w.catalogue().rowCount(); ++r)  // every thumbnail, for the screenshot
            QTRY_VERIFY_WITH_TIMEOUT(!w.catalogue().thumbnail(w.catalogue().artifact(r).id).isNull(), 60000);
        keep(w, "catalogue");

        // 5. Inspection: open, look from the front, export.
        w.cataloguePage().selectArtifact(id);
        QTest::mouseClick(child<QPushButton>(w, "inspectArtifact"), Qt::LeftButton);
        QCOMPARE(w.currentPage(), MainWindow::InspectionStep);
        QTRY_VERIFY_WITH_TIMEOUT(w.inspection().artifactId() == id && child<QLabel>(w, "meshFigures")->text().contains(QLatin1String("Topology")), 60000);
        QTest::mouseClick(child<QPushButton>(w, "viewFront"), Qt::LeftButton);
        QTest::qWait(300);
        const QImage inspectFrame = w.inspection().viewport()->grab();
        QVERIFY2(colourCount(inspectFrame) > 8, "the inspection viewport is blank");
        QVERIFY2(countNear(inspectFrame, ui::Rgb{200, 190, 170}, 70) > 500, "no shaded stone in the inspection view");
        QTest::mouseClick(child<QPushButton>(w, "viewTop"), Qt::LeftButton);
        QVERIFY(std::abs(w.inspection().viewport()->cameraDirection()[2] + 1.0) < 1e-6);  // looking down
        QTest::mouseClick(child<QCheckBox>(w, "showPoints"), Qt::LeftButton);
        QTest::qWait(300);
        QVERIFY2(countNear(w.inspection().viewport()->grab(), ui::Rgb{250, 250, 120}, 30) > 100, "the point cloud does not show");
        QTest::mouseClick(child<QCheckBox>(w, "showPoints"), Qt::LeftButton);
        w.inspection().showArtifact(id);  // back to the first, oblique view for the screenshot
        QTest::qWait(1500);
        keep(w, "inspection");
        const QString glb = dir_.filePath(QStringLiteral("gui-001.glb"));
        QVERIFY(w.inspection().exportTo(glb));
        QVERIFY(QFileInfo(glb).size() > 1000);

        // 6. Annotation: a brush stroke of scar 1, undone, redone, saved.
        QTest::mouseClick(child<QPushButton>(w, "annotateArtifact"), Qt::LeftButton);
        QCOMPARE(w.currentPage(), MainWindow::AnnotationStep);
        QTRY_VERIFY_WITH_TIMEOUT(w.annotation().artifactId() == id && w.annotation().document().faceCount() > 0, 60000);
        QTest::qWait(300);
        AnnotationDocument& doc = w.annotation().document();
        const auto before = doc.labels();
        QTest::mouseClick(child<QToolButton>(w, "toolBrush"), Qt::LeftButton);
        child<QSpinBox>(w, "scarNumber")->setValue(7);
        VtkViewport* annView = w.annotation().viewport();
        const QPoint centre(annView->width() / 2, annView->height() / 2);
        QTest::mousePress(annView, Qt::LeftButton, {}, centre);
        QTest::mouseMove(annView, centre + QPoint(15, 5));
        QTest::mouseRelease(annView, Qt::LeftButton, {}, centre + QPoint(15, 5));
        const auto painted = doc.labels();
        const auto scar7 = std::count(painted.begin(), painted.end(), 7);
        QVERIFY2(scar7 > 0, "the brush painted nothing");
        QCOMPARE(doc.undoStack()->count(), 1);  // one stroke, one undo step
        QTest::mouseClick(child<QToolButton>(w, "undo"), Qt::LeftButton);
        QVERIFY(doc.labels() == before);
        QTest::mouseClick(child<QToolButton>(w, "redo"), Qt::LeftButton);
        QVERIFY(doc.labels() == painted);
        QTest::qWait(300);
        const QImage annFrame = annView->grab();
        QVERIFY2(countNear(annFrame, toRgbForTest(cat::scarColour(7)), 50) > 20, "the painted scar's colour is not on screen");
        keep(w, "annotation");
        QTest::mouseClick(child<QPushButton>(w, "saveAnnotations"), Qt::LeftButton);
        QVERIFY(!doc.modified());

        // The results: catalogue rows, the annotation set, the labels in an exported PLY.
        cat::Catalogue c = cat::Catalogue::open(o.catalogue.toStdString());
        QCOMPARE(c.list().size(), static_cast<std::size_t>(artifacts));
        const auto versions = c.annotationVersions(id, "scars");
        QVERIFY(!versions.empty());
        QCOMPARE(versions.back().labelledFaces, static_cast<std::size_t>(std::count_if(painted.begin(), painted.end(), [](std::int32_t v) { return v != 0; })));
        const QString ply = dir_.filePath(QStringLiteral("gui-001.ply"));
        QVERIFY(w.inspection().exportTo(ply));
        const IndexedMesh back = lithoscan::readMesh(ply.toStdString());
        QCOMPARE(static_cast<qsizetype>(std::count(back.faceLabels.begin(), back.faceLabels.end(), 7)), static_cast<qsizetype>(scar7));
        QVERIFY(QFileInfo::exists(QDir(shots_).filePath(QStringLiteral("annotation.png"))));
    }

private:
    static ui::Rgb toRgbForTest(std::uint32_t rgb) {
        return {static_cast<std::uint8_t>(rgb >> 16), static_cast<std::uint8_t>(rgb >> 8), static_cast<std::uint8_t>(rgb)};
    }
};

int main(int argc, char** argv) {
    VtkViewport::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("LithoscanTest"));
    QApplication::setApplicationName(QStringLiteral("LithoscanGuiTest"));
    GuiSession t;
    return QTest::qExec(&t, argc, argv);
}

#include "test_gui_session.moc"
