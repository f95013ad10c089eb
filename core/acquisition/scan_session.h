// A scan session (DESIGN.md sections 1 and 5): drives the GRBL motion client and the sensor-hub
// client together over the raster of scan_plan.h, keeps every profile exactly once, journals it
// as it arrives (journal.h), and resumes an interrupted session from its folder without scanning
// again what it already has. States:
//
//   Disconnected -> Connected -> Homed -> Calibrated -> Scanning <-> Paused -> Done
//                                                          |  link lost: reconnect with back-off,
//                                                          |  home again, rescan the open line
//                                                          |  (at most maxReconnects times)
//   any state -> Failed (run() throws lithoscan::Error with the cause in words); a GRBL alarm
//   fails at once, after resetting and unlocking the controller, naming the alarm (ALARM:N)
//
// Calibrated means the hub's factory calibration is in hand (HELLO); the calibration stage
// that corrects it is core/processing's. A profile lost on the line is recovered by RESEND; one
// that cannot be is rescanned with its line; duplicates are dropped by their place (line,
// trigger, head). Nothing blocks forever: every wait has a deadline or a progress check.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <stop_token>
#include <string>
#include <string_view>

#include "acquisition/hub_protocol.h"
#include "acquisition/scan_plan.h"
#include "geometry/point_cloud.h"

namespace lithoscan::acq {

enum class SessionState : std::uint8_t { Disconnected, Connected, Homed, Calibrated, Scanning, Paused, Done, Failed };
const char* sessionStateName(SessionState s) noexcept;

struct SessionOptions {
    std::string motionPort, sensorsPort;
    std::filesystem::path sessionDir;
    ScanRegion region;            // default: the whole board
    double pitch = 0.5;           // mm
    bool resume = false;          // continue the session in sessionDir
    // A controller with homing disabled ($22=0, GRBL's default: no limit switches) cannot find
    // its origin. Without this flag such a session fails before any move, saying so; with it,
    // the carriage's position at the start is taken as the board's origin (0, 0) by a G92
    // offset, and session.json says so ("origin": "start position"), so that its calibration
    // is not reused after the gantry is switched off. A lost link then ends the session: the
    // origin went with the controller's reset. With homing enabled the flag changes nothing.
    bool noHoming = false;
    // The machine frame and the board's: after homing GRBL's machine coordinates run from
    // -max_travel ($130, $131) to 0, whatever $23 and the offsets another program left. The
    // board's corner (0, 0) is `boardInset` mm inside the travel's minimum end (DESIGN.md
    // section 5: the travel is -40..1090 x -40..590 on the board). The session plans in the
    // board frame and moves in a work frame it sets itself (G21 G90 G54, G92), verified from
    // the controller's WCO.
    double boardInset = 40;
    // The scan's moves are checked against the travel before any move, with a message when the
    // board does not fit. Off only to test the controller's own soft limits (ALARM:2).
    bool checkTravel = true;
    double scanFeed = 3000;       // mm/min while profiles are taken
    double travelFeed = 6000;     // mm/min between lines
    std::chrono::seconds reconnectTimeout{30};   // per lost link
    int maxReconnects = 5;        // lost links per run before the session fails (never a loop)
    std::chrono::milliseconds alarmResetTimeout{5000};  // reset and unlock after an alarm
    int maxLineAttempts = 4;      // scans of one line before the session fails
    std::chrono::milliseconds bannerTimeout{3000};
    std::chrono::seconds homingTimeout{120};
};

struct SessionProgress {
    SessionState state = SessionState::Disconnected;
    int linesDone = 0, linesTotal = 0;
    std::size_t profiles = 0, profilesExpected = 0;
    double fraction = 0;
    double secondsLeft = -1;   // estimate, -1 while unknown
    std::string message;       // what is happening, for people
};

// One profile kept by the session, with its place in the raster.
struct SessionFrame {
    int line = 0;
    std::int64_t trigger = 0;
    ProfileMessage profile;
};

struct SessionStats {
    std::size_t profiles = 0, duplicatesDropped = 0, outsidePlan = 0, resumedProfiles = 0;  // by place
    std::size_t reconnects = 0, rescans = 0;
    // From the sensor link, over every connection: profiles sent twice (dropped by sequence),
    // recovered by RESEND, undecodable frames.
    std::size_t streamDuplicates = 0, resendRecovered = 0, decodeErrors = 0;
    std::uint64_t journalTruncatedBytes = 0;
};

class ScanSession {
public:
    explicit ScanSession(SessionOptions options);
    ~ScanSession();

    void onProgress(std::function<void(const SessionProgress&)> f);
    void onFrame(std::function<void(const SessionFrame&)> f);
    void onLog(std::function<void(std::string_view)> f);
    // The hub's HELLO (device, firmware, factory calibration), once it is known: from the hub,
    // or from the journal of a resumed session. Before the first frame; on the run() thread.
    void onHello(std::function<void(const HelloReply&)> f);

    // Runs the session to Done. Throws Error when it fails (state Failed) or Cancelled when
    // the stop token was triggered (the journal is kept: resume later).
    void run(std::stop_token stop = {});
    void pause();   // thread-safe: feed hold at the next check
    void resume();  // thread-safe

    SessionState state() const noexcept;
    const ScanPlan& plan() const noexcept;
    const SessionStats& stats() const noexcept;
    // Every profile kept, as points with the hub's factory calibration, ordered by place.
    PointCloud points() const;

private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

// Reads a session folder's journal: the profiles kept (by place) and whether it is complete.
struct JournalSummary {
    std::size_t profiles = 0, duplicates = 0, linesDone = 0;
    bool complete = false;
};
JournalSummary summariseJournal(const std::filesystem::path& sessionDir);

}  // namespace lithoscan::acq
