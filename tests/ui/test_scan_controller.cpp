// ScanController (issue 15, "Scan session") on lithoscan-gantry-sim (found through
// LITHOSCAN_GANTRY_SIM), as the scan page drives it:
//   - the demo gantry connects, calibrates on its spheres (four heads' residual lines, each
//     smaller after than before; calibration.json written) and scans its board to Done: the
//     session's journal is complete, the points came through pointsArrived from heads 0-3 and
//     lie on the board around the demo's tools, and every point taken was handed over by
//     the time scanFinished is emitted; a pause holds the scan (Paused) and resume goes on;
//   - a step asked for while another runs changes nothing;
//   - stop mid-scan (from a pause) gives Stopped and canResume(), the session is listed as
//     unfinished, and resume() finishes the same session from its journal with exactly as many
//     profiles as an uninterrupted scan of the same region, the board showing all its points;
//   - problems on a simulator this test starts itself (demoGantry off): a hard-limit alarm and
//     a gantry that goes away for good each give problem(message, what to do) naming what
//     happened, and the controller ends in Failed (resumable), not hung; a link that drops and
//     comes back ends the scan Done or Failed, never hung, and a lost link is told at once with
//     the cables to check; a missing port is reported at Connect, and a work folder that
//     cannot be made at once (not by ending the application);
//   - the way out of an alarm (issue 16): on a controller whose limit switch is still pressed,
//     Unlock resets and unlocks it and says the switch is pressed, Home homes off it (Idle at
//     the pull-off); neither runs before Connect or while the other runs; Home on a controller
//     without homing ($22=0) fails in words.
// Waits have generous deadlines as a safety net only: no pass/fail depends on a duration.
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <memory>
#include <set>

#include "acquisition/scan_session.h"
#include "controllers/scan_controller.h"
#include "pipeline/simulated_gantry.h"
#include "synthetic/board_scene.h"
#include "synthetic/scene_json.h"

using namespace lithoscan;
using namespace lithoscan::ui;
using State = ScanController::State;

namespace {

constexpr int kLong = 600000;  // ms: a safety net for a loaded machine, not a requirement

// The points a controller hands over, by head.
struct PointLog {
    std::array<std::size_t, 4> perHead{};
    std::size_t total = 0, outside = 0;
    acq::ScanRegion region;
    void attach(ScanController& c) {
        QObject::connect(&c, &ScanController::scanStarted, &c, [this] { *this = PointLog{{}, 0, 0, region}; });
        QObject::connect(&c, &ScanController::pointsArrived, &c, [this](int head, const QVector<float>& xyz) {
            QVERIFY(head >= 0 && head < 4);
            QCOMPARE(xyz.size() % 3, 0);
            perHead[static_cast<std::size_t>(head)] += static_cast<std::size_t>(xyz.size() / 3);
            total += static_cast<std::size_t>(xyz.size() / 3);
            for (qsizetype i = 0; i < xyz.size(); i += 3) {
                const double x = xyz[i], y = xyz[i + 1], z = xyz[i + 2];
                // On the board, within the scanned region (with the heads' reach), above the glass.
                outside += x < region.x0 - 30 || x > region.x1 + 30 || y < region.y0 - 30 || y > region.y1 + 30 || z < -2 || z > 80;
            }
        });
    }
};

}  // namespace

class TestScanController : public QObject {
    Q_OBJECT

    QTemporaryDir dir_;
    std::size_t fullProfiles_ = 0, fullPoints_ = 0;  // of the uninterrupted demo scan
    acq::ScanRegion demoRegion_;

    ScanSettings demoSettings(const QString& work) const {
        ScanSettings s;
        s.demoGantry = true;
        s.workFolder = dir_.filePath(work);
        s.demoArtifacts = 2;
        s.demoSeed = 3;
        return s;
    }

    // The settings of a curator's gantry on serial ports: here a simulator started by the test.
    static ScanSettings portSettings(const pipeline::SimulatedGantry& sim, const std::filesystem::path& work) {
        ScanSettings s;
        s.demoGantry = false;
        s.motionPort = QString::fromStdString(sim.motion());
        s.sensorsPort = QString::fromStdString(sim.sensors());
        s.workFolder = QString::fromStdString(work.string());
        s.region = {100, 100, 400, 300};
        return s;
    }

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        if (qEnvironmentVariableIsSet("LITHOSCAN_KEEP_TEST_DIR")) {  // the simulators' logs, to look at
            dir_.setAutoRemove(false);
            qInfo("work folder kept: %s", qPrintable(dir_.path()));
        }
        QVERIFY2(qEnvironmentVariableIsSet("LITHOSCAN_GANTRY_SIM"), "run through ctest: LITHOSCAN_GANTRY_SIM names the simulator");
    }

    void demoConnectCalibrateScanToDone() {
        ScanController c;
        c.setSettings(demoSettings(QStringLiteral("demo")));
        PointLog points;
        points.attach(c);
        QSignalSpy states(&c, &ScanController::stateChanged);
        QSignalSpy problems(&c, &ScanController::problem);
        QSignalSpy calibrated(&c, &ScanController::calibrationFinished);
        QSignalSpy finished(&c, &ScanController::scanFinished);
        std::size_t atFinished = 0;
        connect(&c, &ScanController::scanFinished, this, [&] { atFinished = points.total; });
        QString doneLine;
        connect(&c, &ScanController::logMessage, this, [&doneLine](const QString& l) {
            if (l.startsWith(QLatin1String("Scan done: "))) doneLine = l;
        });

        c.connectGantry();
        QTRY_VERIFY_WITH_TIMEOUT(c.state() == State::Connected || c.state() == State::Failed, kLong);
        QCOMPARE(c.state(), State::Connected);
        QVERIFY(QFileInfo::exists(c.demoScene()));
        const synth::BoardScene scene = synth::readBoardScene(c.demoScene().toStdString());
        QCOMPARE(scene.artifacts.size(), std::size_t{2});

        // Calibrate on the spheres. When its end is announced the gantry is free again, so a
        // slot may start the scan at once (the demo's main window does).
        State stateAtCalibrationEnd = State::Failed;
        bool busyAtCalibrationEnd = true;
        connect(&c, &ScanController::calibrationFinished, this, [&] {
            stateAtCalibrationEnd = c.state();
            busyAtCalibrationEnd = c.busy();
        });
        c.calibrate();
        QCOMPARE(c.state(), State::Calibrating);
        // Asked for while it runs, a scan changes nothing.
        c.startScan();
        QCOMPARE(c.state(), State::Calibrating);
        QVERIFY(c.sessionFolder().isEmpty());
        QVERIFY(calibrated.wait(kLong));
        QVERIFY2(calibrated.at(0).at(0).toBool(), qPrintable(calibrated.at(0).at(1).toStringList().join(QLatin1Char('\n'))));
        const QStringList lines = calibrated.at(0).at(1).toStringList();
        QCOMPARE(lines.size(), 4);
        for (int h = 0; h < 4; ++h) {
            QVERIFY2(lines[h].startsWith(QStringLiteral("head %1: ").arg(QChar(u'A' + h))), qPrintable(lines[h]));
            // "residual BEFORE -> AFTER mm rms": the calibration made the heads agree better.
            const QRegularExpressionMatch m = QRegularExpression(QStringLiteral("residual ([0-9.]+) -> ([0-9.]+) mm")).match(lines[h]);
            QVERIFY2(m.hasMatch(), qPrintable(lines[h]));
            QVERIFY2(m.captured(2).toDouble() < m.captured(1).toDouble(), qPrintable(lines[h]));
        }
        QVERIFY(c.calibrated());
        QCOMPARE(stateAtCalibrationEnd, State::Connected);
        QVERIFY(!busyAtCalibrationEnd);
        QVERIFY(QFileInfo::exists(c.calibrationFile()));
        QTRY_COMPARE_WITH_TIMEOUT(c.state(), State::Connected, kLong);
        QVERIFY(points.total > 0);  // the spheres' points streamed too

        // Scan the board around the tools; pause once points come, then resume.
        ScanSettings s = c.settings();
        s.region = c.suggestedRegion();
        demoRegion_ = s.region;
        c.setSettings(s);
        points.region = s.region;
        QVERIFY(s.region.x1 - s.region.x0 < 1050);  // the tools' part of the board, not all of it
        c.startScan();
        QCOMPARE(c.state(), State::Scanning);
        const QString folder = c.sessionFolder();
        QVERIFY(folder.startsWith(QDir(dir_.filePath(QStringLiteral("demo/sessions"))).path()));
        QTRY_VERIFY_WITH_TIMEOUT(points.total > 2000 || c.state() != State::Scanning, kLong);
        c.pause();
        QTRY_VERIFY_WITH_TIMEOUT(c.state() == State::Paused || c.state() == State::Done, kLong);
        const bool paused = c.state() == State::Paused;
        if (paused) {
            QVERIFY(c.busy());
            c.resume();
            QTRY_VERIFY_WITH_TIMEOUT(c.state() != State::Paused, kLong);
        }
        QVERIFY(finished.wait(kLong) || finished.count() == 1);
        QCOMPARE(finished.count(), 1);
        QCOMPARE(finished.at(0).at(0).toString(), folder);
        QCOMPARE(c.state(), State::Done);
        QVERIFY(!c.canResume());
        QCOMPARE(problems.count(), 0);
        QVERIFY2(paused, "the scan ended before the pause took hold");

        // Every point taken was handed over by the time the scan was reported done: none comes
        // later (the wait gives a late block the chance to show), and the log line counts them all.
        QTest::qWait(300);
        QCOMPARE(points.total, atFinished);
        QCOMPARE(c.pointsTaken(), points.total);
        QCOMPARE(doneLine.section(QLatin1Char(' '), 2, 2).toULongLong(), static_cast<qulonglong>(points.total));
        for (int h = 0; h < 4; ++h) QVERIFY2(points.perHead[static_cast<std::size_t>(h)] > 100, qPrintable(QString::number(h)));
        QCOMPARE(points.outside, std::size_t{0});

        const acq::JournalSummary j = acq::summariseJournal(folder.toStdString());
        QVERIFY(j.complete);
        QVERIFY(j.profiles > 0);
        fullProfiles_ = j.profiles;
        fullPoints_ = points.total;
        QVERIFY(QFileInfo::exists(QDir(folder).filePath(QStringLiteral("calibration.json"))));
        QVERIFY(ScanController::unfinishedSessions(s.workFolder).isEmpty());
    }

    void stopThenResumeFinishesTheSameSession() {
        if (fullProfiles_ == 0) QSKIP("needs the uninterrupted scan of demoConnectCalibrateScanToDone");
        ScanController c;
        ScanSettings s = demoSettings(QStringLiteral("resume"));
        s.region = demoRegion_;
        c.setSettings(s);
        PointLog points;
        points.region = s.region;
        points.attach(c);
        QSignalSpy finished(&c, &ScanController::scanFinished);
        c.connectGantry();
        QTRY_VERIFY_WITH_TIMEOUT(c.state() == State::Connected || c.state() == State::Failed, kLong);
        QCOMPARE(c.state(), State::Connected);
        QCOMPARE(c.suggestedRegion().x0, demoRegion_.x0);  // the same demo board

        double fraction = 0;
        connect(&c, &ScanController::progressChanged, this, [&fraction](double f, double, const QString&) { fraction = f; });
        c.startScan();
        const QString folder = c.sessionFolder();
        // Stopped about half way, so that what the board shows after Resume tells whether the
        // first half is still there.
        QTRY_VERIFY_WITH_TIMEOUT(fraction > 0.4 || c.state() != State::Scanning, kLong);
        QCOMPARE(c.state(), State::Scanning);
        // Stopped from a pause: the held arm must wake to stop.
        c.pause();
        QTRY_VERIFY_WITH_TIMEOUT(c.state() != State::Scanning, kLong);
        QCOMPARE(c.state(), State::Paused);
        c.stop();
        QTRY_VERIFY_WITH_TIMEOUT(c.state() != State::Scanning && c.state() != State::Paused, kLong);
        QCOMPARE(c.state(), State::Stopped);
        QVERIFY(c.canResume());
        QVERIFY(!c.busy());
        QCOMPARE(finished.count(), 0);
        const acq::JournalSummary partial = acq::summariseJournal(folder.toStdString());
        QVERIFY(!partial.complete);
        QVERIFY(partial.profiles > 0);
        QVERIFY(partial.profiles < fullProfiles_);
        QCOMPARE(ScanController::unfinishedSessions(s.workFolder), QStringList{folder});
        const std::size_t beforeStop = points.total;
        QVERIFY(beforeStop < fullPoints_ * 8 / 10);

        c.resume();
        QCOMPARE(c.state(), State::Scanning);
        QVERIFY(finished.wait(kLong) || finished.count() == 1);
        QCOMPARE(finished.at(0).at(0).toString(), folder);
        QCOMPARE(c.state(), State::Done);
        const acq::JournalSummary whole = acq::summariseJournal(folder.toStdString());
        QVERIFY(whole.complete);
        QCOMPARE(whole.profiles, fullProfiles_);  // nothing lost, nothing twice
        // The board shows the whole scan again: the journal's points, then the new ones (the
        // journal's come without the strips neighbouring lines share twice).
        qInfo("points: uninterrupted %zu, before the stop %zu, shown after resuming %zu", fullPoints_, beforeStop, points.total);
        QVERIFY(points.total > fullPoints_ * 9 / 10);
        QVERIFY(points.total <= fullPoints_);
        QCOMPARE(c.pointsTaken(), points.total);
        QVERIFY(ScanController::unfinishedSessions(s.workFolder).isEmpty());
    }

    void aMissingPortIsReportedAtConnect() {
        ScanController c;
        ScanSettings s;
        s.demoGantry = false;
        s.workFolder = dir_.filePath(QStringLiteral("noport"));
        s.motionPort = QStringLiteral("/dev/ttyLITHOSCAN-NONE");
        s.sensorsPort = QStringLiteral("/dev/ttyLITHOSCAN-NONE2");
        c.setSettings(s);
        QSignalSpy problems(&c, &ScanController::problem);
        c.connectGantry();
        QCOMPARE(problems.count(), 1);
        QVERIFY(problems.at(0).at(0).toString().contains(QLatin1String("/dev/ttyLITHOSCAN-NONE")));
        QVERIFY(!problems.at(0).at(1).toString().isEmpty());
        QCOMPARE(c.state(), State::Disconnected);
        c.startScan();  // not connected: said so, nothing starts
        QCOMPARE(problems.count(), 2);
        QVERIFY(!c.busy());
    }

    void anUnusableWorkFolderIsAProblem() {
        // A work folder under a plain file cannot be made: said so, and the application goes on.
        QFile file(dir_.filePath(QStringLiteral("plain-file")));
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.close();
        ScanController c;
        c.setSettings(demoSettings(QStringLiteral("plain-file/work")));
        QSignalSpy problems(&c, &ScanController::problem);
        c.connectGantry();
        QVERIFY(problems.wait(kLong) || problems.count() == 1);
        QVERIFY2(problems.at(0).at(0).toString().contains(QLatin1String("plain-file")), qPrintable(problems.at(0).at(0).toString()));
        QTRY_COMPARE_WITH_TIMEOUT(c.state(), State::Failed, kLong);
        QVERIFY(!c.busy());
    }

    void anAlarmIsAProblemWithAdvice() {
        const std::filesystem::path work = dir_.filePath(QStringLiteral("alarm")).toStdString();
        std::filesystem::create_directories(work);
        pipeline::SimulatedGantry sim(work, "alarm", {"--artifacts", "1", "--seed", "4", "--speed", "100", "--alarm-after", "30"});
        ScanController c;
        c.setSettings(portSettings(sim, work));
        QSignalSpy problems(&c, &ScanController::problem);
        c.connectGantry();
        QCOMPARE(c.state(), State::Connected);
        c.startScan();
        QVERIFY(problems.wait(kLong) || problems.count() == 1);
        QCOMPARE(problems.count(), 1);
        const QString message = problems.at(0).at(0).toString(), advice = problems.at(0).at(1).toString();
        QVERIFY2(message.contains(QLatin1String("alarm"), Qt::CaseInsensitive), qPrintable(message));
        QVERIFY2(message.contains(QLatin1String("limit"), Qt::CaseInsensitive), qPrintable(message));
        QVERIFY2(advice.contains(QLatin1String("limit switches")), qPrintable(advice));
        QTRY_COMPARE_WITH_TIMEOUT(c.state(), State::Failed, kLong);
        QVERIFY(c.canResume());
        QTRY_VERIFY_WITH_TIMEOUT(!c.busy(), kLong);
    }

    void aDroppedLinkIsAProblemAndTheScanGoesOn() {
        const std::filesystem::path work = dir_.filePath(QStringLiteral("glitch")).toStdString();
        std::filesystem::create_directories(work);
        // Both links hang up half a second after the hub's HELLO, then take a reconnect.
        pipeline::SimulatedGantry sim(work, "glitch", {"--artifacts", "1", "--seed", "4", "--speed", "5", "--disconnect-after", "0.5"});
        ScanController c;
        c.setSettings(portSettings(sim, work));
        QSignalSpy problems(&c, &ScanController::problem);
        QSignalSpy finished(&c, &ScanController::scanFinished);
        QStringList log;
        connect(&c, &ScanController::logMessage, this, [&log](const QString& l) { log << l; });
        c.connectGantry();
        c.startScan();
        // The scan ends (Done, or Failed when the session cannot go on without homing), never hangs.
        QTRY_VERIFY_WITH_TIMEOUT(!c.busy() && (c.state() == State::Done || c.state() == State::Failed), kLong);
        const QString why = log.join(QLatin1Char('\n'));
        // A link lost is told to the curator at once, in words, with the cables to check.
        const bool lost = why.contains(QLatin1String("link lost"));
        if (lost) QVERIFY2(problems.count() >= 1, qPrintable(why));
        for (const auto& p : problems) {
            const QString m = p.at(0).toString();  // what happened: the link lost, or its port gone
            QVERIFY2(m.contains(QLatin1String("lost")) || m.contains(QLatin1String("port")), qPrintable(m));
            QVERIFY2(p.at(1).toString().contains(QLatin1String("cable")), qPrintable(p.at(1).toString()));
        }
        if (c.state() == State::Done) {
            QCOMPARE(finished.count(), 1);
            QVERIFY(acq::summariseJournal(c.sessionFolder().toStdString()).complete);
        } else {
            QVERIFY2(problems.count() >= 1, qPrintable(why));
            QVERIFY(c.canResume());
        }
        if (!lost) qInfo("the session did not notice the hang-up (its transport reopened the links): %s", qPrintable(why));
    }

    void aGantryThatGoesAwayIsAProblemWithAdvice() {
        const std::filesystem::path work = dir_.filePath(QStringLiteral("gone")).toStdString();
        std::filesystem::create_directories(work);
        auto sim = std::make_unique<pipeline::SimulatedGantry>(work, "gone", std::vector<std::string>{"--artifacts", "1", "--seed", "4", "--speed", "100"});
        ScanController c;
        c.setSettings(portSettings(*sim, work));
        QSignalSpy problems(&c, &ScanController::problem);
        double fraction = 0;
        connect(&c, &ScanController::progressChanged, this, [&fraction](double f, double, const QString&) { fraction = f; });
        c.connectGantry();
        c.startScan();
        QTRY_VERIFY_WITH_TIMEOUT(fraction > 0.02 || problems.count() > 0, kLong);
        QCOMPARE(problems.count(), 0);
        sim.reset();  // the cable is pulled and stays out
        // First the link is lost (the session tries to reconnect), then the session gives up.
        QTRY_VERIFY_WITH_TIMEOUT(problems.count() >= 2, kLong);
        QCOMPARE(problems.count(), 2);
        QVERIFY2(problems.at(0).at(0).toString().contains(QLatin1String("link to the gantry was lost")), qPrintable(problems.at(0).at(0).toString()));
        const QString message = problems.at(1).at(0).toString(), advice = problems.at(1).at(1).toString();
        QVERIFY2(message.contains(QLatin1String("could not reconnect")), qPrintable(message));
        QVERIFY2(advice.contains(QLatin1String("cables")), qPrintable(advice));
        QVERIFY2(advice.contains(QLatin1String("Resume")), qPrintable(advice));
        QTRY_COMPARE_WITH_TIMEOUT(c.state(), State::Failed, kLong);
        QVERIFY(c.canResume());
        QTRY_VERIFY_WITH_TIMEOUT(!c.busy(), kLong);
        QCOMPARE(ScanController::unfinishedSessions(c.settings().workFolder), QStringList{c.sessionFolder()});
    }

    void unlockAndHomeAreTheWayOutOfAnAlarm() {
        const std::filesystem::path work = dir_.filePath(QStringLiteral("unlock")).toStdString();
        std::filesystem::create_directories(work);
        pipeline::SimulatedGantry sim(work, "pressed", {"--artifacts", "1", "--seed", "4", "--speed", "100", "--hard-limit-hit"});
        ScanController c;
        c.setSettings(portSettings(sim, work));  // the region is not used: nothing is scanned
        QSignalSpy problems(&c, &ScanController::problem);
        QSignalSpy finished(&c, &ScanController::motionActionFinished);
        QVERIFY(!c.canDriveMotion());
        c.unlockGantry();  // not connected: refused in words, nothing started
        QCOMPARE(problems.count(), 1);
        QVERIFY(!c.busy());
        c.connectGantry();
        QCOMPARE(c.state(), State::Connected);
        QVERIFY(c.canDriveMotion());

        c.unlockGantry();
        QVERIFY(c.busy());
        QVERIFY(!c.canDriveMotion());
        c.homeGantry();  // while the unlock runs: refused, no second job
        QVERIFY(finished.wait(kLong) || finished.count() == 1);
        QCOMPARE(finished.count(), 1);
        QVERIFY2(finished.at(0).at(0).toBool(), qPrintable(finished.at(0).at(1).toString()));
        const QString unlocked = finished.at(0).at(1).toString();
        QVERIFY2(unlocked.contains(QLatin1String("Unlocked ($X)")), qPrintable(unlocked));
        QVERIFY2(unlocked.contains(QLatin1String("reports Idle")), qPrintable(unlocked));
        QVERIFY2(unlocked.contains(QLatin1String("limit switch is still pressed (Pn:X)")), qPrintable(unlocked));
        QTRY_VERIFY_WITH_TIMEOUT(c.canDriveMotion(), kLong);

        c.homeGantry();
        QVERIFY(finished.wait(kLong) || finished.count() == 2);
        QCOMPARE(finished.count(), 2);
        const QString homed = finished.at(1).at(1).toString();
        QVERIFY2(finished.at(1).at(0).toBool(), qPrintable(homed));
        QVERIFY2(homed.contains(QLatin1String("Homed ($H)")), qPrintable(homed));
        // Idle $27 (1 mm) off the switches, which homing released.
        QVERIFY2(homed.contains(QLatin1String("reports Idle at machine position -1.000, -1.000")), qPrintable(homed));
        QVERIFY2(!homed.contains(QLatin1String("still pressed")), qPrintable(homed));
        QCOMPARE(problems.count(), 1);
        QCOMPARE(c.state(), State::Connected);
        QTRY_VERIFY_WITH_TIMEOUT(!c.busy(), kLong);

        // A controller without homing cannot home: the failure says why.
        pipeline::SimulatedGantry plain(work, "nohoming", {"--artifacts", "0", "--speed", "100", "--homing-disabled"});
        c.setSettings(portSettings(plain, work));
        c.homeGantry();
        QVERIFY(finished.wait(kLong) || finished.count() == 3);
        QCOMPARE(finished.count(), 3);
        QVERIFY(!finished.at(2).at(0).toBool());
        QVERIFY2(finished.at(2).at(1).toString().contains(QLatin1String("homing is disabled")), qPrintable(finished.at(2).at(1).toString()));
        QCOMPARE(problems.count(), 2);
        QTRY_VERIFY_WITH_TIMEOUT(!c.busy(), kLong);
    }
};

QTEST_GUILESS_MAIN(TestScanController)
#include "test_scan_controller.moc"
