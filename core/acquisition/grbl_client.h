// A motion client for any GRBL 1.1 controller (DESIGN.md section 5; GRBL 1.1 interface
// documentation, github.com/gnea/grbl/wiki/Grbl-v1.1-Interface): banner and reset handling,
// `ok`/`error:N` per line, `ALARM:N`, `[MSG:...]` and other pushed lines, `?` status reports,
// homing, unlock, moves, jogging with cancel, feed hold and resume, soft reset, and
// character-counting streaming against the controller's receive buffer: GRBL 1.1's serial ring
// of 128 bytes holds 127 (one slot tells full from empty), and its line buffer takes at most 79
// characters and the newline (LINE_BUFFER_SIZE 80: a longer line is answered error:11 and
// dropped). Status is polled at a fixed rate (GRBL's interface guide: at most 5-10 Hz): GRBL
// merges `?` that arrive before it has reported, and answers none during homing or a critical
// alarm, so a report is never taken as the answer to a particular `?`. The machine is at rest
// when every line was answered, a report that came after the last answer says Idle, and the
// position is the last move's target.
//
// Single-threaded and pumped: pump() reads what arrived, answers the oldest line in flight per
// `ok`/`error`, and sends queued lines while they fit the receive buffer. Every wait has a
// deadline; failures are values (GrblReply, GrblFailure), never an endless block.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "acquisition/transport.h"

namespace lithoscan::acq {

// A curator-readable explanation of GRBL's error:N and ALARM:N codes (GRBL 1.1 tables).
std::string grblErrorText(int code);
std::string grblAlarmText(int code);
// A short name for ALARM:N ("hard limit", "soft limit", ...), for messages that name the alarm.
const char* grblAlarmName(int code) noexcept;
// GRBL 1.1 halts on a critical event (a hard or soft limit; the list adds 10, a homing
// failure on a dual axis that some 1.1 builds treat alike): it sends `[MSG:Reset to continue]`
// and then reads nothing and answers no `?` until a soft reset (0x18).
bool grblAlarmIsCritical(int code) noexcept;

enum class GrblState : std::uint8_t { Unknown, Idle, Run, Hold, Jog, Alarm, Door, Check, Home, Sleep };
const char* grblStateName(GrblState s) noexcept;

struct GrblStatus {
    GrblState state = GrblState::Unknown;
    int subState = -1;           // Hold:0/1, Door:0..3
    double mpos[3] = {0, 0, 0};  // machine position, mm (from WPos + WCO when only WPos is sent)
    double wco[3] = {0, 0, 0};   // last work coordinate offset seen
    bool wcoInReport = false;    // this report carried WCO (GRBL sends it after a change and every 10-30 reports)
    double wpos(int axis) const noexcept { return mpos[axis] - wco[axis]; }  // work position
    double feed = 0;             // mm/min
    int plannerFree = -1, rxFree = -1;  // Bf: fields when the controller reports them
    std::string pins;            // Pn: limit/probe/door pins
    std::string raw;             // the whole report
};
// Parses "<Idle|MPos:1.000,2.000,0.000|FS:0,0|...>"; nullopt when it is not a status report.
// `lastWco` supplies the offset for reports that carry WPos only.
// `scale` converts the report's units to mm (25.4 when the controller reports inches, $13=1).
std::optional<GrblStatus> parseGrblStatus(std::string_view line, const double* lastWco = nullptr, double scale = 1.0);

// The answer to one streamed line.
struct GrblReply {
    bool ok = false;
    int error = 0;           // error:N, or 0
    std::string message;     // grblErrorText(error), or why the line got no answer
};

// Why a high-level operation did not complete.
struct GrblFailure {
    enum class Kind : std::uint8_t { None, Timeout, Disconnected, Error, Alarm, NotGrbl, Reset } kind = Kind::None;
    std::string message;
    explicit operator bool() const noexcept { return kind != Kind::None; }
};

struct GrblOptions {
    std::size_t rxBufferSize = 127;       // usable bytes of GRBL's 128-byte serial ring (RX_BUFFER_SIZE - 1)
    std::size_t maxLineLength = 80;       // bytes with the newline (GRBL's LINE_BUFFER_SIZE)
    std::chrono::milliseconds statusInterval{100};  // '?' at 10 Hz at most
    std::chrono::milliseconds bannerTimeout{3000};
    std::chrono::milliseconds statusTimeout{1000};
    std::chrono::milliseconds writeTimeout{1000};
};

class GrblClient {
public:
    using LineHandler = std::function<void(std::string_view line)>;

    GrblClient(Transport& transport, GrblOptions options = {});

    // Soft reset (0x18) and wait for the "Grbl 1.1x ['$' for help]" banner. NotGrbl if the
    // device answers with something else or nothing; the version is kept (version()).
    GrblFailure connect();
    const std::string& version() const noexcept { return version_; }

    // Queues a line (without newline) for character-counted streaming; returns its id.
    // Throws InvalidArgument for lines longer than maxLineLength with their newline, or with a
    // newline inside: the client never makes GRBL drop a line.
    std::uint64_t send(std::string line);
    // Reads and dispatches for up to `timeout` (returns earlier when something was handled).
    // False when the link is down (see failure()).
    bool pump(std::chrono::milliseconds timeout);
    // The reply to line `id` once it has come; waits (pumping) up to `timeout`.
    std::optional<GrblReply> waitReply(std::uint64_t id, std::chrono::milliseconds timeout);
    // Sends one line and waits for its reply.
    GrblReply command(const std::string& line, std::chrono::milliseconds timeout);

    // Real-time commands: not queued, not counted, answered by no `ok`.
    bool requestStatus();          // '?'
    // '?' when statusInterval has passed since the last one: call as often as you like.
    bool pollStatus();
    bool feedHold();               // '!'
    bool cycleStart();             // '~'
    bool jogCancel();              // 0x85
    bool softReset();              // 0x18: drops every line in flight and queued

    std::optional<GrblStatus> queryStatus(std::chrono::milliseconds timeout);
    GrblFailure home(std::chrono::milliseconds timeout);     // $H, then waits for Idle
    GrblFailure unlock();                                    // $X
    // `$$`: GRBL prints every setting as "$N=value" and then `ok`. The settings by number, or
    // nullopt when the controller did not answer within `timeout`.
    std::optional<std::map<int, std::string>> readSettings(std::chrono::milliseconds timeout);
    // `$#`: the work coordinate offsets and the like, "[G54:x,y,z]" ... "[G92:x,y,z]", "[TLO:z]",
    // by name ("G54", "G92", ...) with their text; nullopt without an answer in time.
    std::optional<std::map<std::string, std::string>> readOffsets(std::chrono::milliseconds timeout);
    // $13=1: GRBL reports positions and offsets in inches. Reports are converted to mm.
    void setReportsInInches(bool inches) noexcept { scale_ = inches ? 25.4 : 1.0; }
    // G90 G1 to (x, y) at `feed` mm/min, streamed; does not wait.
    std::uint64_t moveTo(double x, double y, double feed);
    std::uint64_t jog(double dx, double dy, double feed);   // $J=G91 ...
    // Waits (polling at the fixed rate) until atRest().
    GrblFailure waitIdle(std::chrono::milliseconds timeout);
    // Every line answered, a status report received after the last answer says Idle, and the
    // work position is the last G90 move's target (a report from before the move started
    // cannot pass for its end). Any other line ($H, a jog, G92) and a reset forget the target.
    bool atRest() const noexcept;

    std::uint64_t statusReportsReceived() const noexcept { return statusCount_; }
    std::size_t bytesInFlight() const noexcept { return inFlightBytes_; }
    std::size_t linesQueued() const noexcept { return queue_.size(); }
    const std::optional<GrblStatus>& lastStatus() const noexcept { return status_; }
    std::optional<int> alarm() const noexcept { return alarm_; }  // set by ALARM:N until unlock/reset
    // A critical alarm (ALARM:1, 2 or 10, or `[MSG:Reset to continue]`): the controller answers
    // nothing until resetAfterAlarm().
    bool criticalAlarm() const noexcept { return critical_; }
    const GrblFailure& failure() const noexcept { return failure_; }
    void clearAlarm() { alarm_.reset(); }
    // What GRBL 1.1 requires after an alarm: a soft reset (0x18), its banner (an `ok` for the
    // line the reset aborted may come first and is ignored), then `$X` for the alarm lock the
    // controller restarts in. Bounded by `timeout`; the position after a hard limit is still
    // lost, so the caller homes before trusting it. Failure when any step did not answer.
    GrblFailure resetAfterAlarm(std::chrono::milliseconds timeout);
    // Stops whatever the machine is doing and empties its planner without losing the position,
    // as GRBL 1.1 allows: a feed hold ('!'), Hold:0 (the hold complete) or Idle, then 0x18 and
    // the banner. Bounded by `timeout`.
    GrblFailure stopKeepingPosition(std::chrono::milliseconds timeout);

    // Every line the controller pushes on its own ([MSG:...], [GC:...], ALARM:N, banners, ...).
    void onPushedLine(LineHandler h) { pushed_ = std::move(h); }

private:
    struct Line {
        std::uint64_t id;
        std::string text;  // with '\n'
    };
    bool writeRaw(std::string_view bytes);
    void flushQueue();
    void handleLine(std::string_view line);
    // Answers every line in flight (and, unless `queuedToo` is false, every queued one) with `why`.
    void failAllInFlight(const std::string& why, bool queuedToo = true);
    void recordReply(std::uint64_t id, GrblReply reply);

    Transport& t_;
    GrblOptions opt_;
    std::string version_;
    std::string partial_;
    std::deque<Line> queue_, inFlight_;
    std::size_t inFlightBytes_ = 0;
    std::uint64_t nextId_ = 1;
    std::deque<std::pair<std::uint64_t, GrblReply>> replies_;  // recent answers, bounded
    std::optional<GrblStatus> status_;
    std::uint64_t statusCount_ = 0, statusAtLastAnswer_ = 0;
    std::chrono::steady_clock::time_point lastPoll_{};
    std::optional<std::pair<double, double>> target_;  // last G90 move's target, work frame
    std::optional<int> alarm_;
    std::map<int, std::string> settings_;  // "$N=value" lines seen
    std::map<std::string, std::string> offsets_;  // "[G54:...]" and the like
    double scale_ = 1.0;
    bool sawBanner_ = false;
    bool awaitingBanner_ = false;  // after our 0x18: answers are stale, lines wait for the banner
    bool critical_ = false;
    GrblFailure failure_;
    LineHandler pushed_;
};

}  // namespace lithoscan::acq
