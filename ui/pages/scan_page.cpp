// The scan session page (scan_page.h).
#include "pages/scan_page.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QRadioButton>
#include <QScrollArea>
#include <QVBoxLayout>

#include <cmath>

#include "acquisition/transport.h"
#include "base/error.h"
#include "controllers/scan_controller.h"
#include "pages/board_map.h"
#include "synthetic/scene_json.h"
#include "pages/page_layout.h"
#include "viewport/point_stream.h"
#include "viewport/vtk_viewport.h"

namespace lithoscan::ui {

namespace {

// QProgressBar::setValue repaints at once (a synchronous repaint()) whenever the bar changes
// visibly. In a window with a GL viewport that is a whole composed frame inside the progress
// signal: 40-130 ms on a software renderer, measured. With updates off it only sets the value;
// turning them on again schedules an ordinary update(), painted with the next frame.
void setValueWithoutRepaint(QProgressBar* bar, int value) {
    bar->setUpdatesEnabled(false);
    bar->setValue(value);
    bar->setUpdatesEnabled(true);
}

QString formatSeconds(double s) {
    if (s < 0) return ScanPage::tr("time left: estimating");
    const int t = static_cast<int>(std::lround(s));
    if (t >= 3600) return ScanPage::tr("time left: %1 h %2 min").arg(t / 3600).arg((t % 3600) / 60);
    if (t >= 60) return ScanPage::tr("time left: %1 min %2 s").arg(t / 60).arg(t % 60);
    return ScanPage::tr("time left: %1 s").arg(t);
}

QPushButton* button(const QString& text, const char* name, const QString& tip, QWidget* parent) {
    auto* b = new QPushButton(text, parent);
    b->setObjectName(QLatin1String(name));
    b->setToolTip(tip);
    return b;
}

}  // namespace

ScanPage::ScanPage(ScanController& controller, QWidget* parent) : QWidget(parent), controller_(controller) {
    setObjectName(QStringLiteral("scanPage"));
    auto* gantryBox = new QGroupBox(tr("Gantry"), this);
    demo_ = new QRadioButton(tr("Demo gantry (the built-in simulator)"), gantryBox);
    demo_->setObjectName(QStringLiteral("demoGantry"));
    serial_ = new QRadioButton(tr("Serial ports"), gantryBox);
    serial_->setObjectName(QStringLiteral("serialPorts"));
    motion_ = new QComboBox(gantryBox);
    motion_->setObjectName(QStringLiteral("motionPort"));
    motion_->setEditable(true);
    motion_->setToolTip(tr("The motion controller's port (GRBL 1.1), e.g. /dev/ttyACM0; type a path if it is not listed."));
    sensors_ = new QComboBox(gantryBox);
    sensors_->setObjectName(QStringLiteral("sensorsPort"));
    sensors_->setEditable(true);
    sensors_->setToolTip(tr("The sensor hub's port (the four laser heads)."));
    refresh_ = button(tr("Refresh"), "refreshPorts", tr("List the serial ports again"), gantryBox);
    connect_ = button(tr("&Connect"), "connectGantry", tr("Connect to the gantry (the demo starts its simulator)"), gantryBox);
    // The way out of GRBL's alarm lock (issue 16): GRBL wants a reset, then $X or $H.
    unlock_ = button(tr("Un&lock"), "unlockGantry",
                     tr("After an alarm: reset the motion controller and unlock it ($X). The arm may move again, but its "
                        "position is not trusted until it is homed"),
                     gantryBox);
    home_ = button(tr("H&ome"), "homeGantry",
                   tr("Reset the motion controller and home the arm ($H), so that it knows its position again; "
                      "it backs off a limit switch it stands on"),
                   gantryBox);
    auto* gantryForm = new QFormLayout(gantryBox);
    gantryForm->addRow(demo_);
    gantryForm->addRow(serial_);
    gantryForm->addRow(tr("Motion:"), motion_);
    gantryForm->addRow(tr("Sensors:"), sensors_);
    auto* gantryButtons = new QHBoxLayout;
    gantryButtons->addWidget(refresh_);
    gantryButtons->addWidget(connect_);
    gantryForm->addRow(gantryButtons);
    auto* alarmButtons = new QHBoxLayout;
    alarmButtons->addWidget(unlock_);
    alarmButtons->addWidget(home_);
    gantryForm->addRow(alarmButtons);
    demo_->setChecked(true);

    auto* calBox = new QGroupBox(tr("Calibration"), this);
    calibrate_ = button(tr("C&alibrate on the spheres"), "calibrate",
                        tr("Scan the calibration artifact (five spheres) and correct the four heads from it"), calBox);
    residuals_ = new QLabel(tr("Not calibrated: the heads' factory calibration is used."), calBox);
    residuals_->setObjectName(QStringLiteral("residuals"));
    residuals_->setWordWrap(true);
    residuals_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* calLayout = new QVBoxLayout(calBox);
    calLayout->addWidget(calibrate_);
    calLayout->addWidget(residuals_);

    auto* scanBox = new QGroupBox(tr("Scan"), this);
    map_ = new BoardMap(scanBox);
    map_->setObjectName(QStringLiteral("boardMap"));
    map_->setMinimumHeight(150);
    pitch_ = new QDoubleSpinBox(scanBox);
    pitch_->setObjectName(QStringLiteral("pitch"));
    pitch_->setRange(0.1, 6.4);
    pitch_->setSingleStep(0.1);
    pitch_->setDecimals(1);
    pitch_->setValue(0.5);
    pitch_->setSuffix(tr(" mm"));
    pitch_->setToolTip(tr("Distance between profiles and between their points; 0.2 mm is the paper's, 0.5 mm is quicker."));
    start_ = button(tr("&Start"), "startScan", tr("Home the arm and scan the region (Ctrl+R)"), scanBox);
    start_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
    pause_ = button(tr("&Pause"), "pauseScan", tr("Hold the arm; the session stays open"), scanBox);
    resume_ = button(tr("Res&ume"), "resumeScan", tr("Go on after a pause, a stop or a problem, from the journal"), scanBox);
    stop_ = button(tr("S&top"), "stopScan", tr("Stop the scan; its journal is kept and it can resume later"), scanBox);
    progress_ = new QProgressBar(scanBox);
    progress_->setObjectName(QStringLiteral("scanProgress"));
    progress_->setRange(0, 1000);
    progress_->setFormat(QStringLiteral("%p %"));
    timeLeft_ = new QLabel(scanBox);
    timeLeft_->setObjectName(QStringLiteral("timeLeft"));
    points_ = new QLabel(scanBox);
    points_->setObjectName(QStringLiteral("pointsTaken"));
    state_ = new QLabel(ScanController::stateName(controller.state()), scanBox);
    state_->setObjectName(QStringLiteral("scanState"));
    auto* scanForm = new QFormLayout(scanBox);
    scanForm->addRow(map_);
    scanForm->addRow(tr("Pitch:"), pitch_);
    auto* run = new QHBoxLayout;
    for (QPushButton* b : {start_, pause_, resume_, stop_}) run->addWidget(b);
    scanForm->addRow(run);
    scanForm->addRow(progress_);
    scanForm->addRow(timeLeft_);
    scanForm->addRow(points_);
    scanForm->addRow(tr("State:"), state_);

    auto* panel = new QWidget(this);
    auto* leftLayout = new QVBoxLayout(panel);
    leftLayout->addWidget(gantryBox);
    leftLayout->addWidget(calBox);
    leftLayout->addWidget(scanBox);
    leftLayout->addStretch();
    auto* left = new QScrollArea(this);
    left->setWidget(panel);
    left->setWidgetResizable(true);
    left->setFrameShape(QFrame::NoFrame);
    left->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    left->setMinimumWidth(380);
    left->setMaximumWidth(440);

    view_ = new VtkViewport(this);
    view_->setObjectName(QStringLiteral("scanViewport"));
    view_->setBackground(QColor(30, 34, 40));
    for (std::size_t h = 0; h < 4; ++h) {
        heads_[h] = std::make_unique<PointStreamActor>();
        heads_[h]->setDisplayBudget(1'500'000);  // per head: llvmpipe keeps interactive frame rates
        heads_[h]->setPointSize(2.0f);
        view_->add(*heads_[h]);
    }
    placeSideBySide(*this, left, view_, view_);

    connect(refresh_, &QPushButton::clicked, this, &ScanPage::refreshPorts);
    connect(connect_, &QPushButton::clicked, this, [this] {
        applySettings();
        if (controller_.state() == ScanController::State::Disconnected || controller_.state() == ScanController::State::Failed)
            controller_.connectGantry();
        else
            controller_.disconnectGantry();
    });
    connect(unlock_, &QPushButton::clicked, this, [this] {
        applySettings();
        controller_.unlockGantry();
        updateButtons();  // busy now: no second step until this one ends
    });
    connect(home_, &QPushButton::clicked, this, [this] {
        applySettings();
        controller_.homeGantry();
        updateButtons();
    });
    connect(&controller_, &ScanController::motionActionFinished, this, &ScanPage::updateButtons);
    connect(calibrate_, &QPushButton::clicked, this, [this] {
        applySettings();
        controller_.calibrate();
    });
    connect(start_, &QPushButton::clicked, this, [this] {
        applySettings();
        controller_.startScan();
    });
    connect(pause_, &QPushButton::clicked, &controller_, &ScanController::pause);
    connect(resume_, &QPushButton::clicked, &controller_, &ScanController::resume);
    connect(stop_, &QPushButton::clicked, &controller_, &ScanController::stop);
    connect(demo_, &QRadioButton::toggled, this, &ScanPage::updateButtons);
    connect(&controller_, &ScanController::stateChanged, this, [this](ScanController::State s) {
        state_->setText(ScanController::stateName(s));
        if (s == ScanController::State::Connected && !controller_.demoScene().isEmpty()) {
            map_->setRegion(controller_.suggestedRegion());
            try {
                std::vector<QPolygonF> footprints;
                for (const auto& a : synth::readBoardScene(controller_.demoScene().toStdString()).artifacts) {
                    QPolygonF poly;
                    for (const auto& p : a.footprint) poly << QPointF(p.x(), p.y());
                    footprints.push_back(poly);
                }
                map_->setFootprints(std::move(footprints));
            } catch (const Error&) {
                // The map shows no footprints; the scan is unaffected.
            }
        }
        updateButtons();
    });
    connect(&controller_, &ScanController::progressChanged, this, [this](double f, double secondsLeft, const QString& message) {
        setValueWithoutRepaint(progress_, static_cast<int>(f * 1000));
        timeLeft_->setText(formatSeconds(secondsLeft) + (message.isEmpty() ? QString() : QStringLiteral(" · ") + message));
    });
    connect(&controller_, &ScanController::scanStarted, this, [this] {
        for (auto& h : heads_) h->clear();
        cameraFitted_ = false;
        progress_->setValue(0);
    });
    connect(&controller_, &ScanController::pointsArrived, this, [this](int head, const QVector<float>& xyz) {
        heads_[static_cast<std::size_t>(head) & 3u]->append(std::span<const float>(xyz.constData(), static_cast<std::size_t>(xyz.size())),
                                                           static_cast<Head>(head));
        points_->setText(tr("%L1 points taken").arg(controller_.pointsTaken()));
        if (!cameraFitted_) {
            // Looking down on the region being scanned, as on the board.
            const acq::ScanRegion r = controller_.activeRegion();
            view_->setStandardView(StandardView::Top);
            view_->resetCamera({r.x0, r.x1, r.y0, r.y1, 0, 60});
            cameraFitted_ = true;
        }
        view_->render();
    });
    connect(&controller_, &ScanController::calibrationFinished, this, [this](bool ok, const QStringList& lines) {
        // One short line per head here; the whole report in the tooltip and the log.
        QStringList shortLines;
        for (const QString& l : lines) shortLines << l.section(QLatin1Char(';'), 0, 0);
        residuals_->setText((ok ? tr("Calibrated:") : tr("Calibration failed:")) + QLatin1Char('\n') + shortLines.join(QLatin1Char('\n')));
        residuals_->setToolTip(lines.join(QLatin1Char('\n')));
    });
    connect(map_, &BoardMap::regionChanged, this, &ScanPage::applySettings);
    refreshPorts();
    updateButtons();
}

ScanPage::~ScanPage() {
    for (auto& h : heads_) view_->remove(*h);
}

void ScanPage::refreshPorts() {
    const QString m = motion_->currentText(), s = sensors_->currentText();
    motion_->clear();
    sensors_->clear();
    try {
        for (const auto& p : acq::listSerialPorts()) {
            const QString path = QString::fromStdString(p.path), text = path + QStringLiteral("  ") + QString::fromStdString(p.description);
            motion_->addItem(path);
            sensors_->addItem(path);
            motion_->setItemData(motion_->count() - 1, text, Qt::ToolTipRole);
        }
    } catch (const Error& e) {
        motion_->setToolTip(tr("The serial ports cannot be listed: %1").arg(QString::fromStdString(e.what())));
    }
    motion_->setEditText(m);
    sensors_->setEditText(s);
}

void ScanPage::setPorts(const QString& motion, const QString& sensors) {
    motion_->setEditText(motion);
    sensors_->setEditText(sensors);
    if (!motion.isEmpty()) serial_->setChecked(true);
}

void ScanPage::applySettings() {
    ScanSettings s = controller_.settings();
    s.demoGantry = demo_->isChecked();
    s.motionPort = motion_->currentText().trimmed();
    s.sensorsPort = sensors_->currentText().trimmed();
    s.region = map_->region();
    s.pitch = pitch_->value();
    controller_.setSettings(s);
}

void ScanPage::updateButtons() {
    using S = ScanController::State;
    const S s = controller_.state();
    const bool connected = s != S::Disconnected && s != S::Failed;
    const bool running = s == S::Scanning || s == S::Paused || s == S::Calibrating;
    motion_->setEnabled(!demo_->isChecked() && !connected);
    sensors_->setEnabled(!demo_->isChecked() && !connected);
    demo_->setEnabled(!connected);
    serial_->setEnabled(!connected);
    connect_->setText(connected ? tr("Dis&connect") : tr("&Connect"));
    connect_->setEnabled(!running);
    calibrate_->setEnabled(connected && !running);
    start_->setEnabled(connected && !running);
    pause_->setEnabled(s == S::Scanning);
    resume_->setEnabled(s == S::Paused || ((s == S::Stopped || s == S::Failed || s == S::Connected) && controller_.canResume()));
    stop_->setEnabled(running);
    unlock_->setEnabled(controller_.canDriveMotion());
    home_->setEnabled(controller_.canDriveMotion());
}

}  // namespace lithoscan::ui
