// lithoscan: the desktop application (issue 15). Thin: the window is ui/main's, the work is
// ui/controllers' and core's.
//   lithoscan [--demo] [--artifacts N] [--catalogue CAT] [--work DIR]
// --demo goes straight into a session on the built-in gantry simulator: it connects, calibrates
// on the spheres and scans a board of synthetic tools; the curator confirms the grouping.
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QStandardPaths>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "main/main_window.h"
#include "viewport/vtk_viewport.h"

int main(int argc, char** argv) {
    // VTK 9.1 draws through GLEW and needs GLX: on Wayland, XWayland (DESIGN.md section 4).
    if (std::getenv("QT_QPA_PLATFORM") == nullptr && std::getenv("WAYLAND_DISPLAY") != nullptr) setenv("QT_QPA_PLATFORM", "xcb", 0);
    if (std::getenv("QT_QPA_PLATFORM") == nullptr && std::getenv("DISPLAY") == nullptr && std::getenv("WAYLAND_DISPLAY") == nullptr) {
        std::fprintf(stderr, "lithoscan: there is no display (DISPLAY is not set); run lithoscan-cli demo for the headless job\n");
        return 4;
    }
    lithoscan::ui::VtkViewport::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("Lithoscan"));
    QApplication::setApplicationName(QStringLiteral("Lithoscan"));
    QApplication::setApplicationVersion(QStringLiteral(LITHOSCAN_VERSION));

    QCommandLineParser parser;
    parser.setApplicationDescription(QApplication::translate("main", "Measured, annotated 3D models of stone tools"));
    parser.addHelpOption();
    parser.addVersionOption();
    const QCommandLineOption demo(QStringLiteral("demo"), QApplication::translate("main", "Start a session on the built-in demo gantry"));
    const QCommandLineOption artifacts(QStringLiteral("artifacts"), QApplication::translate("main", "Tools on the demo board"),
                                       QStringLiteral("N"), QStringLiteral("6"));
    const QCommandLineOption catalogue(QStringLiteral("catalogue"),
                                       QApplication::translate("main", "The catalogue to open (a .lithocat file or a PostgreSQL URL)"),
                                       QStringLiteral("CAT"));
    const QCommandLineOption work(QStringLiteral("work"), QApplication::translate("main", "Folder for sessions and results"), QStringLiteral("DIR"));
    parser.addOptions({demo, artifacts, catalogue, work});
    parser.process(app);

    const QString data = QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation);
    lithoscan::ui::MainWindowOptions options;
    options.demo = parser.isSet(demo);
    options.demoArtifacts = std::clamp(parser.value(artifacts).toInt(), 1, 300);
    options.workFolder = parser.isSet(work) ? parser.value(work) : QDir(data).filePath(QStringLiteral("work"));
    options.catalogue = parser.isSet(catalogue) ? parser.value(catalogue) : QDir(data).filePath(QStringLiteral("catalogue.lithocat"));
    QDir().mkpath(data);

    lithoscan::ui::MainWindow window(options);
    window.resize(1400, 860);
    window.show();
    return QApplication::exec();
}
