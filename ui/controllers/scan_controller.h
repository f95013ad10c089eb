// ScanController: the scan session page's logic (issue 15, "Scan session"; seed paper section
// II: the four heads on an arm that moves over the glass board). It drives core's ScanSession
// (connect, home, scan with the journal, reconnect on a lost link) and the calibration job in a
// worker thread, and hands the GUI thread what it shows:
//   - the heads' points, converted from profiles in the worker and taken in blocks by a timer
//     (never a signal per profile: the UI thread must not stall, at a million points a second);
//     a resumed session first hands over the points of the profiles its journal holds, and the
//     last block of a step comes before the signal that the step ended;
//   - state changes, progress with the time left, log lines in plain words;
//   - a problem (an unplugged cable, a device alarm) with what to do about it; a lost link is
//     reported when it is lost, while the session reconnects by itself (and again if it cannot);
//   - the way out after an alarm (issue 16): Unlock ($X) and Home ($H), core's motion actions
//     (core/pipeline/motion_actions.h) in the worker, each ending in motionActionFinished.
// With "Demo gantry" it lays the demo board and runs lithoscan-gantry-sim in the background
// (core/pipeline/simulated_gantry.h): the calibration spheres for Calibrate, the board for Scan.
// Sessions live in `workFolder/sessions`; an unfinished one resumes from its journal.
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <QObject>
#include <QString>
#include <QStringList>
#include <QTimer>
#include <QVector>

#include "acquisition/scan_plan.h"

namespace lithoscan::ui {

struct ScanSettings {
    bool demoGantry = true;
    QString motionPort, sensorsPort;   // real gantry
    QString calibrationTarget;         // real gantry: the calibration artifact's spheres (JSON)
    QString workFolder;                // sessions, the demo board, the simulator's logs
    acq::ScanRegion region{0, 0, 1050, 550};
    double pitch = 0.5;                // mm
    // The demo board.
    int demoArtifacts = 6;
    quint64 demoSeed = 1;
    double demoSpeed = 100;            // times a real gantry's speed
};

class ScanController : public QObject {
    Q_OBJECT

public:
    enum class State { Disconnected, Connected, Calibrating, Scanning, Paused, Stopped, Done, Failed };
    Q_ENUM(State)

    explicit ScanController(QObject* parent = nullptr);
    ~ScanController() override;  // stops a running job and waits for it

    void setSettings(const ScanSettings& settings);
    const ScanSettings& settings() const noexcept { return settings_; }
    State state() const noexcept { return state_; }
    bool busy() const noexcept;  // a job runs in the worker
    bool calibrated() const noexcept { return !calibrationFile_.isEmpty(); }
    bool canResume() const noexcept { return resumable_ && !sessionFolder_.isEmpty(); }
    // Unlock and Home may be asked for: a gantry is chosen and nothing runs (Connected, or a
    // scan that stopped, ended or failed, as after an alarm).
    bool canDriveMotion() const noexcept;

    QString sessionFolder() const { return sessionFolder_; }       // the last board session
    QString calibrationFile() const { return calibrationFile_; }   // calibration.json in use
    QString demoScene() const { return demoScene_; }               // scene.json of the demo board
    // The demo board's region with a margin (the whole board for a real gantry).
    acq::ScanRegion suggestedRegion() const;
    std::size_t pointsTaken() const noexcept { return pointsTaken_; }
    // The region the running (or last) scan covers: the spheres' while calibrating.
    acq::ScanRegion activeRegion() const noexcept { return activeRegion_; }

    // Unfinished sessions in workFolder/sessions (newest first), for "resume at the next start".
    static QStringList unfinishedSessions(const QString& workFolder);
    static QString stateName(State s);

public slots:
    void connectGantry();
    void disconnectGantry();
    void calibrate();
    void startScan();
    void resumeSession(const QString& folder);
    // Remembers an unfinished session to resume once the gantry is connected (Resume).
    void resumeSessionLater(const QString& folder);
    void pause();
    void resume();
    void stop();
    // GRBL's way out of an alarm lock: a soft reset and `$X` (the position not trusted), or a
    // soft reset and `$H` (the position found again; Connected afterwards).
    void unlockGantry();
    void homeGantry();

signals:
    void stateChanged(lithoscan::ui::ScanController::State state);
    void progressChanged(double fraction, double secondsLeft, const QString& message);
    // Points of one head (0-3: A-D), x y z per point, board frame (mm).
    void pointsArrived(int head, const QVector<float>& xyz);
    void scanStarted();  // clear the old points
    void logMessage(const QString& line);
    void calibrationFinished(bool ok, const QStringList& lines);
    void scanFinished(const QString& sessionFolder);
    void problem(const QString& message, const QString& whatToDo);
    // An Unlock or Home ended: what was done and where the gantry stands, or why not.
    void motionActionFinished(bool ok, const QString& message);

private:
    struct Worker;
    void run(const QString& what, std::function<void(std::stop_token)> job);
    void setState(State s);
    bool refuseWhileBusy();  // true (and a log line) while a job runs: the step asked for changes nothing
    void post(std::function<void()> f);  // runs f on the GUI thread
    void finish(std::function<void()> f);  // the job's last word: not busy, then post(f)
    void flushPoints();
    void scanJob(const QString& folder, bool resume, bool liveCalibrated, std::stop_token stop);
    void boardScan(const QString& folder, bool resume, std::stop_token stop);
    void replayJournal(const QString& folder);  // a resumed session's points taken before, for the page
    QString motionPortForJob();  // the demo simulator's or the chosen one
    void motionAction(bool home);  // Unlock (false) or Home (true) in the worker

    ScanSettings settings_;
    ScanSettings settingsForJob_;  // what the running job uses (its ports, its region)
    State state_ = State::Disconnected;
    QString sessionFolder_, calibrationFile_, demoScene_;
    bool resumable_ = false;  // sessionFolder_ has a journal to go on from
    acq::ScanRegion demoRegion_{0, 0, 1050, 550};
    acq::ScanRegion activeRegion_{0, 0, 1050, 550};
    std::shared_ptr<Worker> worker_;
    std::jthread thread_;
    std::mutex pointsMutex_;
    std::array<std::vector<float>, 4> pending_;
    std::size_t pointsTaken_ = 0;
    QTimer flushTimer_;
};

}  // namespace lithoscan::ui
