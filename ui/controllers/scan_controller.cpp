// The scan session's logic (scan_controller.h).
#include "controllers/scan_controller.h"

#include <QDateTime>
#include <QDir>
#include <QFileInfo>

#include <filesystem>

#include "acquisition/head_model.h"
#include "acquisition/scan_session.h"
#include "base/error.h"
#include "base/thread_priority.h"
#include "pipeline/calibration_job.h"
#include "pipeline/motion_actions.h"
#include "pipeline/simulated_gantry.h"
#include "processing/board_points.h"
#include "processing/head_calibration.h"
#include "synthetic/board_scene.h"
#include "synthetic/scene_json.h"

namespace lithoscan::ui {

namespace fs = std::filesystem;

// What the worker thread shares with the GUI thread.
struct ScanController::Worker {
    std::mutex mutex;
    std::unique_ptr<pipeline::SimulatedGantry> gantry;  // demo: the board on the simulator
    acq::ScanSession* session = nullptr;                  // while a scan runs: pause and resume
    std::atomic<bool> busy{false};
};

namespace {

fs::path toPath(const QString& s) { return fs::path(s.toStdString()); }

// The worker's folders: an IoError (which the jobs report as a problem) rather than a
// filesystem_error, which would leave the worker thread and end the application.
void makeFolder(const fs::path& folder) {
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) throw IoError(folder, "cannot create the folder: " + ec.message());
}

QString sessionsFolder(const QString& work) { return QDir(work).filePath(QStringLiteral("sessions")); }

QString newSessionFolder(const QString& work, const QString& kind) {
    const QString stamp = QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"));
    return QDir(sessionsFolder(work)).filePath(kind + QLatin1Char('-') + stamp);
}

// What a curator can do about a failed session, from what failed.
QString adviceFor(const std::string& message) {
    const QString m = QString::fromStdString(message);
    if (m.contains(QLatin1String("ALARM"), Qt::CaseInsensitive) || m.contains(QLatin1String("alarm")))
        return ScanController::tr("The gantry stopped with an alarm. Clear the arm's path and check the limit switches, "
                                  "then press Resume: Lithoscan homes again and goes on from the journal.");
    if (m.contains(QLatin1String("link")) || m.contains(QLatin1String("disconnect")) || m.contains(QLatin1String("hang")) ||
        m.contains(QLatin1String("cannot open")) || m.contains(QLatin1String("timed out")) || m.contains(QLatin1String("No such file")))
        return ScanController::tr("The gantry does not answer. Check that its cables are plugged in and its power is on, "
                                  "then press Resume: the session goes on from its journal, nothing scanned is lost.");
    return ScanController::tr("Press Resume to try again from the journal, or start a new session.");
}

}  // namespace

ScanController::ScanController(QObject* parent) : QObject(parent), worker_(std::make_shared<Worker>()) {
    flushTimer_.setInterval(33);
    connect(&flushTimer_, &QTimer::timeout, this, &ScanController::flushPoints);
    flushTimer_.start();
}

ScanController::~ScanController() {
    if (thread_.joinable()) {
        thread_.request_stop();
        thread_.join();
    }
}

void ScanController::setSettings(const ScanSettings& settings) { settings_ = settings; }

bool ScanController::busy() const noexcept { return worker_->busy.load(); }

acq::ScanRegion ScanController::suggestedRegion() const {
    return settings_.demoGantry && !demoScene_.isEmpty() ? demoRegion_ : acq::ScanRegion{0, 0, 1050, 550};
}

QString ScanController::stateName(State s) {
    switch (s) {
        case State::Disconnected: return tr("Not connected");
        case State::Connected: return tr("Connected");
        case State::Calibrating: return tr("Calibrating");
        case State::Scanning: return tr("Scanning");
        case State::Paused: return tr("Paused");
        case State::Stopped: return tr("Stopped (can resume)");
        case State::Done: return tr("Scan done");
        case State::Failed: return tr("Failed");
    }
    return {};
}

QStringList ScanController::unfinishedSessions(const QString& workFolder) {
    QStringList out;
    QDir dir(sessionsFolder(workFolder));
    for (const QFileInfo& f : dir.entryInfoList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Time)) {
        if (!f.fileName().startsWith(QLatin1String("board-"))) continue;
        if (!QFileInfo::exists(QDir(f.filePath()).filePath(QStringLiteral("journal.lsj")))) continue;
        try {
            if (!acq::summariseJournal(toPath(f.filePath())).complete) out << f.filePath();
        } catch (const Error&) {
            // A journal that cannot be read is not offered; the scan page says why when opened.
        }
    }
    return out;
}

void ScanController::post(std::function<void()> f) { QMetaObject::invokeMethod(this, std::move(f), Qt::QueuedConnection); }

void ScanController::finish(std::function<void()> f) {
    // Not busy before the GUI thread hears of the end, so that what it does on hearing it (the
    // page's Resume on Stopped, a scan after the calibration) is not refused as "busy".
    worker_->busy = false;
    post(std::move(f));
}

void ScanController::setState(State s) {
    if (s == state_) return;
    state_ = s;
    emit stateChanged(s);
}

void ScanController::run(const QString& what, std::function<void(std::stop_token)> job) {
    if (busy()) {
        emit logMessage(tr("Busy: wait until the current step has finished, or stop it."));
        return;
    }
    if (thread_.joinable()) thread_.join();
    worker_->busy = true;
    emit logMessage(what);
    thread_ = std::jthread([this, job = std::move(job), worker = worker_](std::stop_token stop) {
        runThisThreadInBackground();  // and the demo gantry it starts (base/thread_priority.h)
        const BackgroundTbbWorkers helpers;
        job(stop);
        worker->busy = false;
    });
}

void ScanController::connectGantry() {
    const ScanSettings s = settings_;
    if (!s.demoGantry) {
        // A real gantry is connected for good when the session opens its ports (and homes);
        // here the ports are checked to exist so that a typo shows at once.
        for (const QString& port : {s.motionPort, s.sensorsPort}) {
            if (port.isEmpty() || !QFileInfo::exists(port)) {
                emit problem(tr("There is no serial port \"%1\".").arg(port),
                             tr("Plug in the gantry's cables, or choose the ports from the list (Refresh lists them again)."));
                return;
            }
        }
        emit logMessage(tr("Gantry ports chosen: motion %1, sensors %2. The arm homes when the scan starts.").arg(s.motionPort, s.sensorsPort));
        setState(State::Connected);
        return;
    }
    run(tr("Starting the demo gantry: laying %1 synthetic stone tools on the board...").arg(s.demoArtifacts), [this, s](std::stop_token) {
        try {
            const fs::path demo = toPath(QDir(s.workFolder).filePath(QStringLiteral("demo")));
            makeFolder(demo);
            synth::BoardOptions options;
            options.artifacts = s.demoArtifacts;
            options.seed = s.demoSeed;
            options.closePairs = s.demoArtifacts >= 4 ? 1 : 0;
            const synth::BoardScene scene = synth::makeBoardScene(options);
            const fs::path scenePath = demo / "scene.json";
            synth::writeBoardScene(scenePath, scene);
            auto gantry = std::make_unique<pipeline::SimulatedGantry>(
                demo, "board", std::vector<std::string>{"--scene", fs::absolute(scenePath).string(), "--speed", std::to_string(s.demoSpeed)});
            const acq::ScanRegion region = pipeline::regionAround(scene, 5);
            {
                std::lock_guard lock(worker_->mutex);
                worker_->gantry = std::move(gantry);
            }
            finish([this, scenePath, region, n = scene.artifacts.size()] {
                demoScene_ = QString::fromStdString(scenePath.string());
                demoRegion_ = region;
                emit logMessage(tr("Demo gantry ready: %1 tools on the board; the simulator speaks GRBL 1.1 and the sensor "
                                   "hub's protocol over two pseudo-terminals.").arg(n));
                setState(State::Connected);
            });
        } catch (const Error& e) {
            finish([this, m = std::string(e.what())] {
                emit problem(tr("The demo gantry did not start: %1").arg(QString::fromStdString(m)),
                             tr("Build lithoscan-gantry-sim (make run builds it) and try again."));
                setState(State::Failed);
            });
        }
    });
}

void ScanController::disconnectGantry() {
    if (busy()) stop();
    if (thread_.joinable()) thread_.join();
    std::lock_guard lock(worker_->mutex);
    worker_->gantry.reset();
    setState(State::Disconnected);
    emit logMessage(tr("Disconnected from the gantry."));
}

bool ScanController::refuseWhileBusy() {
    if (!busy()) return false;
    emit logMessage(tr("Busy: wait until the current step has finished, or stop it."));
    return true;
}

void ScanController::calibrate() {
    if (refuseWhileBusy()) return;
    if (state_ == State::Disconnected) {
        emit problem(tr("The gantry is not connected."), tr("Press Connect first."));
        return;
    }
    const ScanSettings s = settings_;
    const QString folder = newSessionFolder(s.workFolder, QStringLiteral("calibration"));
    setState(State::Calibrating);
    activeRegion_ = pipeline::kDemoSphereRegion;
    pointsTaken_ = 0;
    emit scanStarted();
    run(tr("Calibrating: scanning the %1 calibration spheres...").arg(pipeline::kDemoSpheres.size()), [this, s, folder](std::stop_token stop) {
        try {
            const fs::path session = toPath(folder);
            makeFolder(session.parent_path());
            fs::path target = toPath(s.calibrationTarget);
            std::unique_ptr<pipeline::SimulatedGantry> spheres;
            QString motion = s.motionPort, sensors = s.sensorsPort;
            if (s.demoGantry) {
                // The demo's calibration artifact lies on a board of its own: a second simulator.
                const fs::path demo = toPath(QDir(s.workFolder).filePath(QStringLiteral("demo")));
                target = demo / "calibration-truth.json";
                std::vector<std::string> args = pipeline::demoSphereArgs(target);
                args.insert(args.end(), {"--speed", std::to_string(s.demoSpeed)});
                spheres = std::make_unique<pipeline::SimulatedGantry>(demo, "calibration", std::move(args));
                motion = QString::fromStdString(spheres->motion());
                sensors = QString::fromStdString(spheres->sensors());
            }
            if (target.empty()) throw Error("no calibration target is chosen (the file of the calibration artifact's spheres)");
            ScanSettings scan = s;
            scan.motionPort = motion;
            scan.sensorsPort = sensors;
            scan.region = pipeline::kDemoSphereRegion;
            settingsForJob_ = scan;
            scanJob(folder, false, false, stop);
            if (stop.stop_requested()) throw Cancelled();
            const proc::CalibrationResult r = pipeline::calibrateSession(session, target);
            QStringList lines;
            for (const auto& h : r.heads) lines << QString::fromStdString(pipeline::describeHead(h));
            finish([this, r_ok = r.ok(), lines, file = QString::fromStdString((session / proc::kCalibrationFile).string())] {
                flushPoints();
                if (r_ok) calibrationFile_ = file;
                for (const QString& l : lines) emit logMessage(l);
                emit logMessage(r_ok ? tr("Calibration done: %1").arg(file) : tr("Calibration failed; the heads keep their factory calibration."));
                // Connected before the news: a slot that starts the scan (the demo's) must not
                // have its Scanning overwritten.
                setState(State::Connected);
                emit calibrationFinished(r_ok, lines);
            });
        } catch (const Cancelled&) {
            finish([this] {
                flushPoints();
                setState(State::Connected);
                emit logMessage(tr("Calibration stopped."));
            });
        } catch (const Error& e) {
            finish([this, m = std::string(e.what())] {
                emit problem(tr("Calibration failed: %1").arg(QString::fromStdString(m)), adviceFor(m));
                setState(State::Connected);
            });
        }
    });
}

void ScanController::startScan() {
    if (refuseWhileBusy()) return;
    if (state_ == State::Disconnected) {
        emit problem(tr("The gantry is not connected."), tr("Press Connect first."));
        return;
    }
    ScanSettings s = settings_;
    {
        std::lock_guard lock(worker_->mutex);
        if (s.demoGantry && worker_->gantry) {
            s.motionPort = QString::fromStdString(worker_->gantry->motion());
            s.sensorsPort = QString::fromStdString(worker_->gantry->sensors());
        }
    }
    const QString folder = newSessionFolder(s.workFolder, QStringLiteral("board"));
    settingsForJob_ = s;
    sessionFolder_ = folder;
    pointsTaken_ = 0;
    activeRegion_ = s.region;
    emit scanStarted();
    setState(State::Scanning);
    run(tr("Scanning the board into %1...").arg(folder), [this, folder](std::stop_token stop) { boardScan(folder, false, stop); });
}

void ScanController::resumeSession(const QString& folder) {
    if (refuseWhileBusy()) return;
    ScanSettings s = settings_;
    {
        std::lock_guard lock(worker_->mutex);
        if (s.demoGantry && worker_->gantry) {
            s.motionPort = QString::fromStdString(worker_->gantry->motion());
            s.sensorsPort = QString::fromStdString(worker_->gantry->sensors());
        }
    }
    settingsForJob_ = s;
    sessionFolder_ = folder;
    activeRegion_ = s.region;
    pointsTaken_ = 0;
    emit scanStarted();
    setState(State::Scanning);
    run(tr("Resuming the session %1 from its journal...").arg(folder), [this, folder](std::stop_token stop) { boardScan(folder, true, stop); });
}

void ScanController::replayJournal(const QString& folder) {
    PointCloud taken;
    try {
        std::optional<proc::HeadCalibrations> calibration;
        if (!calibrationFile_.isEmpty()) calibration = proc::readCalibration(toPath(calibrationFile_));
        taken = proc::sessionBoardPoints(toPath(folder), calibration);
    } catch (const Error& e) {
        // The scan can go on without them; the page says why the board starts empty.
        post([this, m = QString::fromStdString(e.what())] { emit logMessage(tr("The points taken before cannot be shown: %1").arg(m)); });
        return;
    }
    std::lock_guard lock(pointsMutex_);
    for (std::size_t i = 0; i < taken.size(); ++i) {
        const auto h = static_cast<std::size_t>(taken.head(i));
        if (h >= pending_.size()) continue;  // no head known: not drawn in a head's colour
        const Eigen::Vector3f p = taken.position(i);
        pending_[h].insert(pending_[h].end(), {p.x(), p.y(), p.z()});
    }
}

void ScanController::boardScan(const QString& folder, bool resume, std::stop_token stop) {
    try {
        // The page cleared the board at scanStarted and the session hands over only the
        // profiles it takes from now on: the journal's come first.
        if (resume) replayJournal(folder);
        scanJob(folder, resume, true, stop);  // returns when the journal is complete
        const QString calibration = calibrationFile_;
        if (!calibration.isEmpty()) {
            std::error_code ec;
            fs::copy_file(toPath(calibration), toPath(folder) / proc::kCalibrationFile, fs::copy_options::overwrite_existing, ec);
            if (ec) throw IoError(toPath(folder) / proc::kCalibrationFile, "cannot copy the calibration into the session: " + ec.message());
        }
        finish([this, folder] {
            flushPoints();
            resumable_ = false;
            setState(State::Done);
            emit logMessage(tr("Scan done: %1 points in %2.").arg(pointsTaken_).arg(folder));
            emit scanFinished(folder);
        });
    } catch (const Cancelled&) {
        finish([this] {
            flushPoints();
            resumable_ = true;
            setState(State::Stopped);
            emit logMessage(tr("Scan stopped. The journal keeps every profile taken: Resume goes on from there."));
        });
    } catch (const Error& e) {
        finish([this, m = std::string(e.what())] {
            flushPoints();
            resumable_ = true;
            setState(State::Failed);
            emit logMessage(tr("The scan failed: %1").arg(QString::fromStdString(m)));
            emit problem(tr("The scan stopped: %1").arg(QString::fromStdString(m)), adviceFor(m));
        });
    }
}

void ScanController::scanJob(const QString& folder, bool resume, bool liveCalibrated, std::stop_token stop) {
    const ScanSettings s = settingsForJob_;
    acq::SessionOptions o;
    o.motionPort = s.motionPort.toStdString();
    o.sensorsPort = s.sensorsPort.toStdString();
    o.sessionDir = toPath(folder);
    o.region = s.region;
    o.pitch = s.pitch;
    o.resume = resume;
    std::error_code ec;
    fs::create_directories(o.sessionDir.parent_path(), ec);
    acq::ScanSession session(o);
    // Live points with the best calibration at hand: the stored one, else the hub's factory one.
    std::optional<proc::HeadCalibrations> corrected;
    if (liveCalibrated && !calibrationFile_.isEmpty()) corrected = proc::readCalibration(toPath(calibrationFile_));
    std::array<acq::HeadGeometry, 4> geometry;
    std::array<double, 4> spacing{};
    const std::uint16_t lateralStep = session.plan().lateralStep;
    session.onHello([&](const acq::HelloReply& hello) {
        for (std::size_t h = 0; h < 4; ++h) {
            geometry[h] = acq::geometryFromCalibration(corrected ? (*corrected)[h] : hello.heads[h]);
            spacing[h] = hello.heads[h].nativeSpacingUm * 1e-3 * lateralStep;
        }
        post([this, device = QString::fromStdString(hello.deviceId), fw = QString::fromStdString(hello.firmware)] {
            emit logMessage(tr("Sensor hub %1, firmware %2: four heads ready.").arg(device, fw));
        });
    });
    PointCloud block;
    session.onFrame([&](const acq::SessionFrame& f) {
        const std::size_t h = f.profile.head & 3u;
        block.clear();
        acq::profileToPoints(f.profile, geometry[h], spacing[h], block);
        std::lock_guard lock(pointsMutex_);
        auto& out = pending_[h];
        for (std::size_t i = 0; i < block.size(); ++i) {
            const Eigen::Vector3f p = block.position(i);
            out.push_back(p.x());
            out.push_back(p.y());
            out.push_back(p.z());
        }
    });
    session.onProgress([this](const acq::SessionProgress& p) {
        post([this, p] {
            if (p.state == acq::SessionState::Paused) setState(State::Paused);
            else if (p.state == acq::SessionState::Scanning && state_ == State::Paused) setState(State::Scanning);
            emit progressChanged(p.fraction, p.secondsLeft, QString::fromStdString(p.message));
        });
    });
    session.onLog([this, timeout = o.reconnectTimeout.count()](std::string_view line) {
        post([this, timeout, l = QString::fromStdString(std::string(line))] {
            emit logMessage(l);
            // The session reconnects by itself; the curator hears of it now, not only if that fails.
            static const QLatin1String lost("link lost: ");
            if (l.startsWith(lost))
                emit problem(tr("The link to the gantry was lost: %1.").arg(l.mid(lost.size()).section(QLatin1String("; reconnecting"), 0, 0)),
                             tr("Check that the gantry's cables are plugged in and its power is on. Lithoscan reconnects by itself "
                                "for %1 s and goes on where it stopped: nothing scanned is lost.").arg(timeout));
        });
    });
    {
        std::lock_guard lock(worker_->mutex);
        worker_->session = &session;
    }
    struct Unregister {
        Worker& w;
        ~Unregister() {
            std::lock_guard lock(w.mutex);
            w.session = nullptr;
        }
    } unregister{*worker_};
    session.run(stop);
}

void ScanController::pause() {
    std::lock_guard lock(worker_->mutex);
    if (worker_->session) {
        worker_->session->pause();
        emit logMessage(tr("Pausing: the arm holds at the next step."));
    }
}

void ScanController::resumeSessionLater(const QString& folder) {
    sessionFolder_ = folder;
    resumable_ = true;
}

void ScanController::resume() {
    if (state_ == State::Stopped || state_ == State::Failed || (state_ == State::Connected && canResume())) {
        if (canResume()) resumeSession(sessionFolder_);
        return;
    }
    std::lock_guard lock(worker_->mutex);
    if (worker_->session) {
        worker_->session->resume();
        emit logMessage(tr("Resuming the scan."));
    }
}

void ScanController::stop() {
    if (thread_.joinable()) thread_.request_stop();
    std::lock_guard lock(worker_->mutex);
    if (worker_->session) worker_->session->resume();  // a paused session must wake to stop
}

bool ScanController::canDriveMotion() const noexcept {
    if (busy()) return false;
    return state_ == State::Connected || state_ == State::Stopped || state_ == State::Done || state_ == State::Failed;
}

QString ScanController::motionPortForJob() {
    if (!settings_.demoGantry) return settings_.motionPort;
    std::lock_guard lock(worker_->mutex);
    return worker_->gantry ? QString::fromStdString(worker_->gantry->motion()) : QString();
}

void ScanController::unlockGantry() { motionAction(false); }
void ScanController::homeGantry() { motionAction(true); }

void ScanController::motionAction(bool home) {
    if (refuseWhileBusy()) return;
    const QString port = motionPortForJob();
    if (!canDriveMotion() || port.isEmpty()) {
        emit problem(tr("The gantry is not connected."), tr("Press Connect first."));
        return;
    }
    pipeline::MotionActionOptions o;
    o.motionPort = port.toStdString();
    run(home ? tr("Homing the arm: reset, then $H...") : tr("Unlocking the motion controller: reset, then $X..."),
        [this, o, home](std::stop_token) {
            const pipeline::MotionActionResult r = home ? pipeline::homeController(o) : pipeline::unlockController(o);
            finish([this, r, home] {
                const QString message = QString::fromStdString(r.message);
                emit logMessage(message);
                if (!r.ok)
                    emit problem(home ? tr("Homing failed: %1").arg(message) : tr("Unlocking failed: %1").arg(message),
                                 tr("Check that the gantry is switched on and its cables are plugged in, and that nothing "
                                    "blocks the arm; then try again."));
                // Homed, the position is known again: the scan may start afresh or resume.
                if (r.ok && home && (state_ == State::Failed || state_ == State::Done)) setState(State::Connected);
                emit motionActionFinished(r.ok, message);
            });
        });
}

void ScanController::flushPoints() {
    std::array<std::vector<float>, 4> taken;
    {
        std::lock_guard lock(pointsMutex_);
        for (std::size_t h = 0; h < 4; ++h) taken[h].swap(pending_[h]);
    }
    for (int h = 0; h < 4; ++h) {
        auto& v = taken[static_cast<std::size_t>(h)];
        if (v.empty()) continue;
        pointsTaken_ += v.size() / 3;
        emit pointsArrived(h, QVector<float>(v.begin(), v.end()));
    }
}

}  // namespace lithoscan::ui
