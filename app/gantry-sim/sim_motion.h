// The simulator's motion controller: enough of GRBL 1.1 that a GRBL client cannot tell it from
// a controller on a real gantry (banner, ok/error:N, ALARM:N, [MSG:], '?' reports, $H, $X, $J=
// jogs with cancel, '!' hold, '~' resume, 0x18 reset, soft limits, a 16-block planner behind a
// 127-byte receive buffer; lines of more than 79 characters answered error:11), with
// trapezoidal moves at the commanded feed and acceleration.
// Hard and soft limits are critical as in GRBL 1.1 (protocol.c, "critical event"): ALARM:N, then
// `[MSG:Reset to continue]`, and nothing else (no line is read, no `?` is answered) until 0x18;
// after the reset the controller is in its alarm lock and needs `$H` or `$X`. A soft limit is
// raised while the offending line is being parsed, so GRBL answers that line with an `ok` when
// the reset aborts it, before its banner. `?` only sets a flag that the main loop serves, as in
// GRBL: requests that arrive before the report is sent get that one report, and none is sent
// during homing or a critical alarm (the flag stays set until homing ends; a reset clears it).
// The machine frame is GRBL's: positions count from where the controller powered on until
// homing, which sets the homed corner so that the travel runs from -max_travel ($130, $131) to 0
// whichever way $23 homes (limits.c; HOMING_FORCE_SET_ORIGIN off), the carriage then $27 (the
// pull-off) away from the switches: machine position -$27 with the switches at the maximum end,
// $27 - max_travel at the minimum end. Work coordinates add the active one of G54..G59 (G10
// L2/L20 P0..P6, kept across resets as GRBL keeps them in EEPROM; a reset selects G54 and G90
// again, as gc_init does) and G92 (cleared by a reset, as in 1.1); `$#` prints them, reports
// carry WCO, and MPos or WPos as `$10` says (bit 0; bit 1 adds Bf:). Startup blocks (`$N0=`)
// run after a reset that does not end in the alarm lock and after homing, answered `>line:ok`.
// A limit switch pressed at power-on (a hard limit hit before the controller was switched off)
// gives `[MSG:Check Limits]` and the alarm lock after every reset (CHECK_LIMITS_AT_INIT), `Pn:X`
// in reports; homing starts from it, and any other move off it is a pin change, ALARM:1 (GRBL
// without HARD_LIMIT_FORCE_STATE_CHECK). The
// carriage itself moves in the board frame (-40..1090 x -40..590 by default), which the hub's
// encoder reports. Time runs at `speed` times the wall clock. Each move segment is handed to a
// listener, so the sensor hub triggers its profiles from the encoder path exactly.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace lithoscan::sim {

struct MotionOptions {
    double xMin = -40, xMax = 1090, yMin = -40, yMax = 590;  // the carriage's travel, mm (board frame)
    double startX = -40, startY = -40;  // where the carriage stands at power-on (board frame)
    int homingDirMask = 0;              // $23: bit 0 X, bit 1 Y home towards the minimum end
    double g54X = 0, g54Y = 0;          // a G54 offset left by another program (machine frame)
    // G10 L2 P1..P6 offsets left by another program (index 0 is G54, overriding g54X/Y when set).
    std::array<std::optional<std::array<double, 2>>, 6> coordSystems{};
    std::vector<std::string> startupBlocks;  // $N0, $N1: run after a reset and after homing, e.g. "G55"
    int statusMask = 1;          // $10 (GRBL's default 1): bit 0 MPos (else WPos), bit 1 Bf:
    double pullOff = 1.0;        // $27, mm (GRBL's default)
    bool limitPressed = false;   // the X switch at the homing end is pressed at power-on
    double reportInterval = 0;   // s of simulated time between reports at least (a busy main loop merges more '?')
    double accel = 800;          // mm/s^2
    double maxFeed = 12000;      // mm/min
    double seekFeed = 6000;      // mm/min, G0 and homing
    // $22=1: alarm at power-on until $H or $X. $22=0 (GRBL's default): no homing ($H is
    // error:5), no soft limits (GRBL refuses $20=1 without homing), and the carriage powers on
    // at the board's corner (0, 0), where the curator put it, with machine position 0, 0.
    bool homingRequired = true;
    bool softLimits = true;      // $20=1 (with homing): a target beyond the travel raises ALARM:2
    double alarmAfter = -1;      // s of simulated run time: a hard-limit alarm in the next move
    double resetAfter = -1;      // s of simulated run time: a reset (0x18) in the middle of the next move
    std::size_t rxBuffer = 127;      // usable bytes of GRBL's 128-byte serial ring
    std::size_t lineBuffer = 80;     // GRBL's LINE_BUFFER_SIZE: at most 79 characters a line
    std::size_t plannerBlocks = 16;
};

// A straight piece of the carriage's path, from (x0, y0) to (x1, y1), simulated time t1 (s).
struct MotionSegment {
    double x0, y0, x1, y1, t1;
};

class GrblSim {
public:
    using Output = std::function<void(const std::string&)>;
    explicit GrblSim(MotionOptions options, Output out);

    void receive(const std::uint8_t* data, std::size_t n);  // bytes from the host
    void advance(double dt);                                  // simulated seconds
    void powerGlitch();       // the link dropped: motion stops, position counts as lost
    void onSegment(std::function<void(const MotionSegment&)> f) { segment_ = std::move(f); }
    // Events worth a line in the simulator's log (a position lost, a fault injected).
    void onNote(std::function<void(const std::string&)> f) { note_ = std::move(f); }

    double x() const { return x_; }
    double y() const { return y_; }
    double time() const { return t_; }
    std::uint64_t rxOverflows() const { return rxOverflows_; }
    std::uint64_t statusRequests() const { return statusRequests_; }
    std::uint64_t statusReports() const { return statusReports_; }

private:
    enum class State { Idle, Run, Hold, Jog, Alarm, Home };
    struct Block {
        double x0, y0, x1, y1, feed;  // feed mm/s
        bool jog = false, homing = false, homingEnd = false;  // homingEnd: the pull-off, the cycle's last block
        double length = 0, duration = 0, elapsed = 0;
        double vPeak = 0, tAcc = 0;
    };
    void realtime(std::uint8_t c);
    void processLines();
    bool processLine(const std::string& line);  // false: planner full, retry later
    void reply(const std::string& s) {
        if (capture_) *capture_ = s;
        else out_(s + "\r\n");
    }
    void reset();
    void plan(Block b);
    double along(const Block& b, double t) const;
    void statusReport();
    void alarm(int code, bool critical);
    void runStartupBlocks();
    bool gcodeLine(const std::string& line);  // false: planner full

    MotionOptions o_;
    Output out_;
    std::function<void(const MotionSegment&)> segment_;
    std::function<void(const std::string&)> note_;
    std::string rx_;  // bytes received, not yet taken as lines
    std::deque<Block> planner_;
    State state_ = State::Alarm;
    bool homed_ = false;
    bool critical_ = false;   // hard or soft limit: everything but reset is ignored
    bool strayOk_ = false;    // the reset answers the line that raised the soft limit
    bool pendingHomeOk_ = false;
    bool limitPressed_ = false;  // a limit pin is active (Pn:X)
    std::string* capture_ = nullptr;  // a startup block's answer goes here, not to the host
    double lastReport_ = -1e300;
    std::uint64_t requestsAtHomingStart_ = 0;
    bool alarmFired_ = false, resetFired_ = false;
    bool absolute_ = true;
    double feed_ = 0;         // modal F, mm/min
    double x_, y_, t_ = 0;
    double mOff_[2] = {0, 0};  // carriage position (board frame) minus machine position
    double wcs_[6][2] = {};    // G54..G59 (EEPROM)
    int active_ = 0;           // the selected work system, 0 = G54
    double g92_[2] = {0, 0};   // WCO = the active system + G92
    double wco(int a) const { return wcs_[active_][a] + g92_[a]; }
    double machine(double board, int a) const { return board - mOff_[a]; }
    bool withinTravel(double bx, double by) const;  // soft limits, in machine coordinates
    bool wcoChanged_ = true;  // the next report carries WCO, as GRBL's after a change
    int reportsSinceWco_ = 0;
    std::uint64_t rxOverflows_ = 0, statusRequests_ = 0, statusReports_ = 0;
    bool statusWanted_ = false;
};

}  // namespace lithoscan::sim
