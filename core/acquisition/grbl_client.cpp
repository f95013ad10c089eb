#include "acquisition/grbl_client.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <thread>

#include "acquisition/deadline.h"
#include "base/error.h"

namespace lithoscan::acq {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

bool parseNumbers(std::string_view s, double* out, int n) {
    for (int i = 0; i < n; ++i) {
        const auto comma = s.find(',');
        const std::string_view part = s.substr(0, comma);
        // std::from_chars for double is in GCC 11+.
        const auto r = std::from_chars(part.data(), part.data() + part.size(), out[i]);
        if (r.ec != std::errc()) return false;
        if (comma == std::string_view::npos) return i == n - 1;
        s.remove_prefix(comma + 1);
    }
    return true;
}

GrblState stateFrom(std::string_view s, int& sub) {
    sub = -1;
    const auto colon = s.find(':');
    if (colon != std::string_view::npos) {
        std::from_chars(s.data() + colon + 1, s.data() + s.size(), sub);
        s = s.substr(0, colon);
    }
    if (s == "Idle") return GrblState::Idle;
    if (s == "Run") return GrblState::Run;
    if (s == "Hold") return GrblState::Hold;
    if (s == "Jog") return GrblState::Jog;
    if (s == "Alarm") return GrblState::Alarm;
    if (s == "Door") return GrblState::Door;
    if (s == "Check") return GrblState::Check;
    if (s == "Home") return GrblState::Home;
    if (s == "Sleep") return GrblState::Sleep;
    return GrblState::Unknown;
}

// A device's words for a message: printable ASCII as it is, anything else as \xNN, so junk
// from a wrong device never reaches a terminal or a dialog raw.
std::string printable(std::string_view s) {
    std::string out;
    for (const char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (u >= 0x20 && u < 0x7f) {
            out += c;
        } else {
            char b[8];
            std::snprintf(b, sizeof b, "\\x%02x", u);
            out += b;
        }
    }
    return out;
}

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", std::abs(v) < 5e-4 ? 0.0 : v);
    return buf;
}

}  // namespace

std::optional<GrblStatus> parseGrblStatus(std::string_view line, const double* lastWco, double scale) {
    if (line.size() < 3 || line.front() != '<' || line.back() != '>') return std::nullopt;
    GrblStatus st;
    st.raw = std::string(line);
    std::string_view body = line.substr(1, line.size() - 2);
    bool first = true, haveM = false, haveW = false, haveWco = false;
    double w[3] = {0, 0, 0};
    if (lastWco) for (int i = 0; i < 3; ++i) st.wco[i] = lastWco[i];
    while (!body.empty()) {
        const auto bar = body.find('|');
        const std::string_view field = body.substr(0, bar);
        if (first) {
            st.state = stateFrom(field, st.subState);
            if (st.state == GrblState::Unknown) return std::nullopt;
            first = false;
        } else if (field.starts_with("MPos:")) {
            haveM = parseNumbers(field.substr(5), st.mpos, 3);
        } else if (field.starts_with("WPos:")) {
            haveW = parseNumbers(field.substr(5), w, 3);
        } else if (field.starts_with("WCO:")) {
            haveWco = parseNumbers(field.substr(4), st.wco, 3);
        } else if (field.starts_with("FS:") || field.starts_with("F:")) {
            double fs[2] = {0, 0};
            const auto v = field.substr(field.find(':') + 1);
            if (parseNumbers(v, fs, 2) || parseNumbers(v, fs, 1)) st.feed = fs[0];
        } else if (field.starts_with("Bf:")) {
            double bf[2];
            if (parseNumbers(field.substr(3), bf, 2)) {
                st.plannerFree = static_cast<int>(bf[0]);
                st.rxFree = static_cast<int>(bf[1]);
            }
        } else if (field.starts_with("Pn:")) {
            st.pins = std::string(field.substr(3));
        }
        if (bar == std::string_view::npos) break;
        body.remove_prefix(bar + 1);
    }
    st.wcoInReport = haveWco;
    for (int i = 0; i < 3; ++i) {
        st.mpos[i] *= scale;
        w[i] *= scale;
        if (haveWco) st.wco[i] *= scale;  // a carried-over WCO is in mm already
    }
    if (!haveM && haveW)
        for (int i = 0; i < 3; ++i) st.mpos[i] = w[i] + st.wco[i];
    if (!haveM && !haveW) return std::nullopt;
    return st;
}

GrblClient::GrblClient(Transport& transport, GrblOptions options) : t_(transport), opt_(options) {}

bool GrblClient::writeRaw(std::string_view bytes) {
    const auto r = t_.write(bytes, opt_.writeTimeout);
    if (r.ok()) return true;
    failure_ = {r.status == IoStatus::Disconnected ? GrblFailure::Kind::Disconnected : GrblFailure::Kind::Timeout,
                "motion controller: " + (r.message.empty() ? std::string("write timed out") : r.message)};
    return false;
}

bool GrblClient::requestStatus() {
    lastPoll_ = Clock::now();
    return writeRaw("?");
}

bool GrblClient::pollStatus() {
    if (Clock::now() - lastPoll_ < opt_.statusInterval) return true;
    return requestStatus();
}

bool GrblClient::atRest() const noexcept {
    if (!inFlight_.empty() || !queue_.empty() || !status_ || statusCount_ <= statusAtLastAnswer_) return false;
    if (status_->state != GrblState::Idle) return false;
    if (!target_) return true;
    return std::abs(status_->wpos(0) - target_->first) < 0.002 && std::abs(status_->wpos(1) - target_->second) < 0.002;
}
bool GrblClient::feedHold() { return writeRaw("!"); }
bool GrblClient::cycleStart() { return writeRaw("~"); }
bool GrblClient::jogCancel() { return writeRaw("\x85"); }

bool GrblClient::softReset() {
    // GRBL empties its receive buffer and planner on reset: nothing in flight will be answered.
    failAllInFlight("the motion controller was reset before answering");
    queue_.clear();
    sawBanner_ = false;
    awaitingBanner_ = true;
    target_.reset();
    return writeRaw("\x18");
}

void GrblClient::failAllInFlight(const std::string& why, bool queuedToo) {
    for (const auto& l : inFlight_) recordReply(l.id, GrblReply{false, 0, why});
    if (queuedToo)
        for (const auto& l : queue_) recordReply(l.id, GrblReply{false, 0, why});
    inFlight_.clear();
    inFlightBytes_ = 0;
}

void GrblClient::recordReply(std::uint64_t id, GrblReply reply) {
    replies_.emplace_back(id, std::move(reply));
    while (replies_.size() > 4096) replies_.pop_front();
}

std::uint64_t GrblClient::send(std::string line) {
    if (line.find('\n') != std::string::npos || line.find('\r') != std::string::npos)
        throw InvalidArgument("a GRBL line must not contain a newline: " + line);
    line += '\n';
    if (line.size() > std::min(opt_.maxLineLength, opt_.rxBufferSize))
        throw InvalidArgument("a GRBL line takes at most " + std::to_string(opt_.maxLineLength - 1) + " characters: " + line);
    const std::uint64_t id = nextId_++;
    target_.reset();  // only moveTo() knows where the machine will be: $H, jogs, G92 ... do not
    queue_.push_back({id, std::move(line)});
    flushQueue();
    return id;
}

void GrblClient::flushQueue() {
    // Character counting (GRBL 1.1 interface, "streaming protocol"): a line goes out only when
    // it fits what is left of the receive buffer after the lines still unanswered.
    // After a reset GRBL flushes its receive buffer once it restarts: nothing goes out before
    // the banner.
    while (!queue_.empty() && !failure_ && !awaitingBanner_ && inFlightBytes_ + queue_.front().text.size() <= opt_.rxBufferSize) {
        Line l = std::move(queue_.front());
        queue_.pop_front();
        if (!writeRaw(l.text)) {
            recordReply(l.id, GrblReply{false, 0, failure_.message});
            return;
        }
        inFlightBytes_ += l.text.size();
        inFlight_.push_back(std::move(l));
    }
}

void GrblClient::handleLine(std::string_view line) {
    if (line.empty()) return;
    if (line == "ok" || line.starts_with("error:")) {
        GrblReply r;
        r.ok = line == "ok";
        if (!r.ok) {
            std::from_chars(line.data() + 6, line.data() + line.size(), r.error);
            r.message = grblErrorText(r.error);
        }
        if (inFlight_.empty() || awaitingBanner_) {
            // An answer to nothing in flight: GRBL 1.1 may answer the line a reset aborted
            // before its banner. It is ignored, never taken as the next line's answer.
            if (pushed_) pushed_(line);
            return;
        }
        Line l = std::move(inFlight_.front());
        inFlight_.pop_front();
        inFlightBytes_ -= l.text.size();
        statusAtLastAnswer_ = statusCount_;
        recordReply(l.id, std::move(r));
        flushQueue();
        return;
    }
    if (line.front() == '<') {
        if (auto st = parseGrblStatus(line, status_ ? status_->wco : nullptr, scale_)) {
            status_ = std::move(*st);
            ++statusCount_;
            if (status_->state == GrblState::Alarm && !alarm_) alarm_ = 0;
        }
        return;
    }
    if (line.size() > 3 && line[0] == '$' && std::isdigit(static_cast<unsigned char>(line[1]))) {
        const auto eq = line.find('=');
        int n = -1;
        if (eq != std::string_view::npos && std::from_chars(line.data() + 1, line.data() + eq, n).ec == std::errc())
            settings_[n] = std::string(line.substr(eq + 1));
    } else if (line.size() > 5 && line.front() == '[' && line.back() == ']' && line.find(':') != std::string_view::npos &&
               (line.starts_with("[G5") || line.starts_with("[G28") || line.starts_with("[G30") || line.starts_with("[G92") ||
                line.starts_with("[TLO") || line.starts_with("[PRB"))) {
        const auto colon = line.find(':');
        offsets_[std::string(line.substr(1, colon - 1))] = std::string(line.substr(colon + 1, line.size() - colon - 2));
    } else if (line.starts_with("ALARM:")) {
        int code = 0;
        std::from_chars(line.data() + 6, line.data() + line.size(), code);
        alarm_ = code;
        if (grblAlarmIsCritical(code)) critical_ = true;
    } else if (line == "[MSG:Reset to continue]") {
        critical_ = true;
        if (!alarm_) alarm_ = 0;
    } else if (line.starts_with("Grbl ")) {
        // A banner: the controller has (re)started and lost whatever was in flight.
        version_ = std::string(line.substr(5, line.find(' ', 5) - 5));
        sawBanner_ = true;
        critical_ = false;
        if (awaitingBanner_) {
            // Our own reset: the lines queued since were held for this banner and go out now.
            awaitingBanner_ = false;
            failAllInFlight("the motion controller restarted before answering", false);
        } else {
            // The controller restarted by itself: nothing queued is sent into a machine whose
            // state we no longer know.
            failAllInFlight("the motion controller restarted before answering");
            queue_.clear();
        }
        if (pushed_) pushed_(line);
        flushQueue();
        return;
    }
    if (pushed_) pushed_(line);
}

bool GrblClient::pump(milliseconds timeout) {
    if (failure_.kind == GrblFailure::Kind::Disconnected) return false;
    std::uint8_t buf[1024];
    const auto r = t_.read(buf, timeout);
    if (r.status == IoStatus::Disconnected) {
        failure_ = {GrblFailure::Kind::Disconnected, "motion controller: " + r.message};
        failAllInFlight(failure_.message);
        return false;
    }
    if (!r.ok()) return r.status == IoStatus::Timeout;
    for (std::size_t i = 0; i < r.bytes; ++i) {
        const char c = static_cast<char>(buf[i]);
        if (c == '\n') {
            if (!partial_.empty() && partial_.back() == '\r') partial_.pop_back();
            handleLine(partial_);
            partial_.clear();
        } else if (partial_.size() < 512) {
            partial_ += c;
        }
    }
    return true;
}

std::optional<GrblReply> GrblClient::waitReply(std::uint64_t id, milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
        for (auto it = replies_.rbegin(); it != replies_.rend(); ++it)
            if (it->first == id) return it->second;
        if (Clock::now() >= deadline) return std::nullopt;
        if (!pump(std::min(timeLeft(deadline), milliseconds(50)))) {
            for (auto it = replies_.rbegin(); it != replies_.rend(); ++it)
                if (it->first == id) return it->second;
            return GrblReply{false, 0, failure_.message};
        }
    }
}

GrblReply GrblClient::command(const std::string& line, milliseconds timeout) {
    const auto id = send(line);
    auto r = waitReply(id, timeout);
    if (!r) return GrblReply{false, 0, "the motion controller did not answer '" + line + "' in time"};
    return *r;
}

GrblFailure GrblClient::connect() {
    failure_ = {};
    partial_.clear();
    t_.discardInput();
    sawBanner_ = false;
    if (!softReset()) return failure_;
    const auto deadline = Clock::now() + opt_.bannerTimeout;
    std::string firstLine;
    auto prev = std::move(pushed_);
    pushed_ = [&](std::string_view l) {
        if (firstLine.empty()) firstLine = std::string(l);
        if (prev) prev(l);
    };
    while (!sawBanner_ && Clock::now() < deadline) {
        if (!pump(std::min(timeLeft(deadline), milliseconds(100)))) break;
        if (!sawBanner_ && !partial_.empty() && partial_.size() > 200) break;  // a binary talker
    }
    pushed_ = std::move(prev);
    if (failure_) return failure_;
    if (!sawBanner_) {
        std::string why = "the device does not answer like a GRBL controller";
        if (!firstLine.empty()) why += " (it said: '" + printable(firstLine.substr(0, 60)) + "')";
        else if (!partial_.empty()) why += " (it sent bytes that are not text lines)";
        else why += " (no banner within " + std::to_string(opt_.bannerTimeout.count()) + " ms after a reset)";
        return {GrblFailure::Kind::NotGrbl, "motion controller: " + why};
    }
    if (!version_.starts_with("1.1"))
        return {GrblFailure::Kind::NotGrbl, "motion controller: GRBL " + version_ + " found, Lithoscan needs GRBL 1.1"};
    // The banner may be followed by [MSG:'$H'|'$X' to unlock]; a status report tells the state.
    queryStatus(opt_.statusTimeout);
    return failure_;
}

std::optional<GrblStatus> GrblClient::queryStatus(milliseconds timeout) {
    const auto before = statusCount_;
    if (!requestStatus()) return std::nullopt;
    const auto deadline = Clock::now() + timeout;
    while (statusCount_ == before && Clock::now() < deadline)
        if (!pump(std::min(timeLeft(deadline), milliseconds(50)))) return std::nullopt;
    if (statusCount_ == before) return std::nullopt;
    return status_;
}

GrblFailure GrblClient::resetAfterAlarm(milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    const int code = alarm_.value_or(0);
    if (!softReset()) return failure_;
    // A banner may already be on its way when the alarm came from a reset we did not send
    // (ALARM:3): then a second one answers ours, and a `$X` sent between them is lost. So `$X`
    // is sent again, at most twice more, when another banner came before its answer.
    for (int attempt = 0; attempt < 3; ++attempt) {
        while (!sawBanner_ && Clock::now() < deadline)
            if (!pump(std::min(timeLeft(deadline), milliseconds(50)))) return failure_;
        if (!sawBanner_)
            return {GrblFailure::Kind::Timeout, "the motion controller did not restart within " + std::to_string(timeout.count()) +
                                                    " ms after a reset (ALARM:" + std::to_string(code) + ")"};
        sawBanner_ = false;
        // GRBL restarts in its alarm lock after an alarm: `$X` lifts it (`$H` would move the
        // arm, which is the curator's decision after a limit was hit).
        const auto r = command("$X", std::max(milliseconds(1), std::min(opt_.statusTimeout, timeLeft(deadline))));
        if (r.ok) {
            alarm_.reset();
            critical_ = false;
            return {};
        }
        if (!sawBanner_ || failure_)
            return {failure_ ? failure_.kind : GrblFailure::Kind::Error, "unlock after the alarm failed: " + r.message};
    }
    return {GrblFailure::Kind::Error, "the motion controller kept restarting after the alarm"};
}

GrblFailure GrblClient::stopKeepingPosition(milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    if (!feedHold()) return failure_;
    // Wait for the hold to complete (Hold:0) or for Idle: a reset before that would lose the
    // position (ALARM:3).
    for (;;) {
        if (failure_) return failure_;
        if (Clock::now() >= deadline)
            return {GrblFailure::Kind::Timeout, "the gantry did not stop within " + std::to_string(timeout.count()) + " ms of a feed hold"};
        const auto st = queryStatus(std::min(timeLeft(deadline), milliseconds(200)));
        if (st && ((st->state == GrblState::Hold && st->subState == 0) || st->state == GrblState::Idle)) break;
        if (st && st->state == GrblState::Alarm) return {GrblFailure::Kind::Alarm, grblAlarmText(alarm_.value_or(0))};
    }
    if (!softReset()) return failure_;
    while (!sawBanner_ && Clock::now() < deadline)
        if (!pump(std::min(timeLeft(deadline), milliseconds(50)))) return failure_;
    if (!sawBanner_) return {GrblFailure::Kind::Timeout, "the motion controller did not restart after the reset"};
    return {};
}

std::optional<std::map<int, std::string>> GrblClient::readSettings(milliseconds timeout) {
    settings_.clear();
    if (!command("$$", timeout).ok) return std::nullopt;
    return settings_;
}

std::optional<std::map<std::string, std::string>> GrblClient::readOffsets(milliseconds timeout) {
    offsets_.clear();
    if (!command("$#", timeout).ok) return std::nullopt;
    return offsets_;
}

GrblFailure GrblClient::unlock() {
    const auto r = command("$X", opt_.statusTimeout);
    if (!r.ok) return {failure_ ? failure_.kind : GrblFailure::Kind::Error, "unlock failed: " + r.message};
    alarm_.reset();
    return {};
}

GrblFailure GrblClient::home(milliseconds timeout) {
    // $H answers `ok` only when the cycle has finished (GRBL blocks during homing).
    alarm_.reset();
    const auto r = command("$H", timeout);
    if (alarm_) return {GrblFailure::Kind::Alarm, "homing: " + grblAlarmText(*alarm_)};
    if (!r.ok) return {failure_ ? failure_.kind : GrblFailure::Kind::Error, "homing: " + r.message};
    return waitIdle(opt_.statusTimeout * 5);
}

std::uint64_t GrblClient::moveTo(double x, double y, double feed) {
    const auto id = send("G90 G1 X" + fmt(x) + " Y" + fmt(y) + " F" + fmt(feed));
    target_ = {std::stod(fmt(x)), std::stod(fmt(y))};  // as GRBL reads the words we sent
    return id;
}

std::uint64_t GrblClient::jog(double dx, double dy, double feed) {
    return send("$J=G91 X" + fmt(dx) + " Y" + fmt(dy) + " F" + fmt(feed));
}

GrblFailure GrblClient::waitIdle(milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
        if (alarm_) return {GrblFailure::Kind::Alarm, grblAlarmText(*alarm_)};
        if (failure_) return failure_;
        if (atRest()) return {};
        if (status_ && status_->state == GrblState::Alarm && statusCount_ > statusAtLastAnswer_)
            return {GrblFailure::Kind::Alarm, grblAlarmText(alarm_.value_or(0))};
        if (inFlight_.empty() && queue_.empty() && !pollStatus()) return failure_;
        if (!pump(std::min(timeLeft(deadline), milliseconds(20)))) return failure_;
        if (Clock::now() >= deadline)
            return {GrblFailure::Kind::Timeout, "the gantry did not come to rest within " +
                                                     std::to_string(timeout.count()) + " ms"};
    }
}

}  // namespace lithoscan::acq
