#include "gantry-sim/sim_motion.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace lithoscan::sim {
namespace {

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", std::abs(v) < 5e-4 ? 0.0 : v);
    return b;
}

// Parses "G90 G1 X10 Y20 F3000" style words; false on a malformed word.
struct Words {
    std::vector<std::pair<char, double>> w;
    bool parse(const std::string& line) {
        std::size_t i = 0;
        while (i < line.size()) {
            const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(line[i])));
            if (c == ' ') { ++i; continue; }
            if (c < 'A' || c > 'Z') return false;
            ++i;
            std::size_t j = i;
            while (j < line.size() && (std::isdigit(static_cast<unsigned char>(line[j])) || line[j] == '.' || line[j] == '-' || line[j] == '+')) ++j;
            if (j == i) return false;
            double v = 0;
            const char* b = line.data() + i;
            if (*b == '+') ++b;
            if (std::from_chars(b, line.data() + j, v).ec != std::errc()) return false;
            w.emplace_back(c, v);
            i = j;
        }
        return true;
    }
};

}  // namespace

GrblSim::GrblSim(MotionOptions options, Output out) : o_(options), out_(std::move(out)), x_(options.startX), y_(options.startY) {
    state_ = o_.homingRequired ? State::Alarm : State::Idle;
    if (!o_.homingRequired) {
        o_.softLimits = false;
        x_ = y_ = 0;
    }
    if (o_.limitPressed) {  // on the X switch at the homing end, where a hard limit left it
        x_ = o_.homingDirMask & 1 ? o_.xMin : o_.xMax;
        limitPressed_ = true;
        state_ = State::Alarm;  // CHECK_LIMITS_AT_INIT
    }
    mOff_[0] = x_;  // machine position 0, 0 where the controller powered on
    mOff_[1] = y_;
    wcs_[0][0] = o_.g54X;
    wcs_[0][1] = o_.g54Y;
    for (std::size_t p = 0; p < o_.coordSystems.size(); ++p)
        if (o_.coordSystems[p]) {
            wcs_[p][0] = (*o_.coordSystems[p])[0];
            wcs_[p][1] = (*o_.coordSystems[p])[1];
        }
}

void GrblSim::runStartupBlocks() {
    // GRBL's system_execute_startup: each stored line is executed and echoed as ">line:ok".
    for (const auto& block : o_.startupBlocks) {
        if (block.empty()) continue;
        std::string answer;
        capture_ = &answer;
        gcodeLine(block);
        capture_ = nullptr;
        out_(">" + block + ":" + answer + "\r\n");
    }
}

bool GrblSim::withinTravel(double bx, double by) const {
    // GRBL's system_check_travel_limits: machine coordinates within -max_travel..0.
    const double mx = machine(bx, 0), my = machine(by, 1);
    return mx <= 1e-9 && mx >= -(o_.xMax - o_.xMin) - 1e-9 && my <= 1e-9 && my >= -(o_.yMax - o_.yMin) - 1e-9;
}

void GrblSim::reset() {
    const bool moving = !planner_.empty() && state_ != State::Hold;
    planner_.clear();
    rx_.clear();
    pendingHomeOk_ = false;
    statusWanted_ = false;
    g92_[0] = g92_[1] = 0;  // GRBL 1.1 clears G92 on a reset; G54..G59 stay (EEPROM)
    active_ = 0;            // gc_init: G54 and G90 again, until a startup block says otherwise
    absolute_ = true;
    wcoChanged_ = true;
    if (strayOk_) reply("ok");  // the aborted line's answer comes before the banner
    strayOk_ = false;
    critical_ = false;
    // A reset while moving loses the position (mc_reset: ALARM:3, reported before the restart's
    // banner); after a completed feed hold (Hold:0) it does not.
    if (moving) {
        homed_ = false;
        state_ = State::Alarm;
        reply("ALARM:3");
        if (note_) note_("reset while moving: ALARM:3, position lost");
    }
    out_("\r\nGrbl 1.1h ['$' for help]\r\n");
    if (limitPressed_) {  // CHECK_LIMITS_AT_INIT: a pressed switch keeps the controller in alarm
        state_ = State::Alarm;
        reply("[MSG:Check Limits]");
    }
    if (state_ == State::Alarm || (o_.homingRequired && !homed_)) {
        state_ = State::Alarm;
        reply("[MSG:'$H'|'$X' to unlock]");
    } else {
        state_ = State::Idle;
        runStartupBlocks();
    }
}

void GrblSim::powerGlitch() {
    planner_.clear();
    rx_.clear();
    pendingHomeOk_ = false;
    homed_ = false;
    mOff_[0] = x_;  // the controller restarts: machine position 0 where the carriage stands
    mOff_[1] = y_;
    g92_[0] = g92_[1] = 0;
    active_ = 0;
    absolute_ = true;
    wcoChanged_ = true;
    state_ = o_.homingRequired ? State::Alarm : State::Idle;
}

void GrblSim::alarm(int code, bool critical) {
    planner_.clear();
    pendingHomeOk_ = false;
    state_ = State::Alarm;
    critical_ = critical;
    if (code == 1) homed_ = false;  // a hard limit stops at once: the position is lost
    reply("ALARM:" + std::to_string(code));
    if (critical) reply("[MSG:Reset to continue]");
}

void GrblSim::statusReport() {
    const char* s = "Idle";
    switch (state_) {
        case State::Idle: s = "Idle"; break;
        case State::Run: s = "Run"; break;
        case State::Hold: s = "Hold:0"; break;  // stops at once: never Hold:1
        case State::Jog: s = "Jog"; break;
        case State::Alarm: s = "Alarm"; break;
        case State::Home: s = "Home"; break;
    }
    const double feed = planner_.empty() || state_ == State::Hold ? 0.0 : planner_.front().feed * 60.0;
    const std::size_t rxFree = o_.rxBuffer > rx_.size() ? o_.rxBuffer - rx_.size() : 0;
    ++statusReports_;
    // $10 bit 0: machine position, else work position (the host adds WCO back); bit 1: Bf.
    const bool mpos = (o_.statusMask & 1) != 0;
    const double px = machine(x_, 0) - (mpos ? 0 : wco(0)), py = machine(y_, 1) - (mpos ? 0 : wco(1));
    std::string r = std::string("<") + s + (mpos ? "|MPos:" : "|WPos:") + num(px) + "," + num(py) + ",0.000";
    if (o_.statusMask & 2)
        r += "|Bf:" + std::to_string(o_.plannerBlocks - std::min(planner_.size(), o_.plannerBlocks)) + "," + std::to_string(rxFree);
    r += "|FS:" + std::to_string(static_cast<int>(std::lround(feed))) + ",0";
    if (limitPressed_) r += "|Pn:X";
    if (wcoChanged_ || reportsSinceWco_ >= 10) r += "|WCO:" + num(wco(0)) + "," + num(wco(1)) + ",0.000";
    out_(r + ">\r\n");
    if (wcoChanged_ || reportsSinceWco_ >= 10) {
        wcoChanged_ = false;
        reportsSinceWco_ = 0;
    } else {
        ++reportsSinceWco_;
    }
}

void GrblSim::realtime(std::uint8_t c) {
    if (critical_ && c != 0x18) return;  // GRBL loops waiting for a reset and reports nothing
    switch (c) {
        case '?':
            statusWanted_ = true;
            ++statusRequests_;
            break;
        case '!':
            if (state_ == State::Run || state_ == State::Jog) state_ = State::Hold;
            break;
        case '~':
            if (state_ == State::Hold) state_ = planner_.empty() ? State::Idle : (planner_.front().jog ? State::Jog : State::Run);
            break;
        case 0x18: reset(); break;
        case 0x85:
            if (state_ == State::Jog || (state_ == State::Hold && !planner_.empty() && planner_.front().jog)) {
                while (!planner_.empty() && planner_.front().jog) planner_.pop_front();
                state_ = planner_.empty() ? State::Idle : State::Run;
            }
            break;
        default: break;
    }
}

void GrblSim::receive(const std::uint8_t* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint8_t c = data[i];
        if (c == '?' || c == '!' || c == '~' || c == 0x18 || c >= 0x80) {
            realtime(c);
            continue;
        }
        if (critical_) continue;  // nothing is read until the reset, which empties the buffer
        if (rx_.size() >= o_.rxBuffer) {
            ++rxOverflows_;  // a real GRBL would lose this byte: the host broke character counting
            std::fprintf(stderr, "lithoscan-gantry-sim: motion receive buffer overflow (the host sent more than %zu bytes ahead)\n", o_.rxBuffer);
            continue;
        }
        rx_ += static_cast<char>(c);
    }
    processLines();
}

void GrblSim::processLines() {
    for (;;) {
        if (pendingHomeOk_) return;  // GRBL reads nothing more while homing
        const auto nl = rx_.find('\n');
        if (nl == std::string::npos) return;
        std::string line = rx_.substr(0, nl);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        // GRBL stores a line's characters but spaces, control characters and comments; from
        // the 80th on it flags an overflow and answers error:11 without executing the line.
        std::size_t kept = 0;
        bool comment = false;
        for (const char c : line) {
            if (c == ';') break;
            if (comment) comment = c != ')';
            else if (c == '(') comment = true;
            else if (static_cast<unsigned char>(c) > ' ') ++kept;
        }
        if (kept >= o_.lineBuffer && !critical_) {
            rx_.erase(0, nl + 1);
            reply("error:11");
            continue;
        }
        if (!processLine(line)) return;  // planner full: the line stays in the buffer
        rx_.erase(0, nl + 1);
    }
}

bool GrblSim::processLine(const std::string& raw) {
    std::string line;
    for (char c : raw)
        if (c != ' ' && c != '\r') line += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (critical_) return true;  // after a hard limit only a reset helps; lines are dropped
    if (line.empty()) {
        reply("ok");
        return true;
    }
    if (line[0] == '$') {
        if (line == "$H") {
            if (!o_.homingRequired) { reply("error:5"); return true; }
            if (state_ != State::Idle && state_ != State::Alarm) { reply("error:8"); return true; }
            // Towards the switches: the maximum end unless $23 sets the axis's bit; then $27
            // back off them (limits_go_home's pull-off), which releases a pressed switch.
            const bool xMin = o_.homingDirMask & 1, yMin = o_.homingDirMask & 2;
            const double sx = xMin ? o_.xMin : o_.xMax, sy = yMin ? o_.yMin : o_.yMax;
            Block seek{x_, y_, sx, sy, o_.seekFeed / 60.0};
            seek.homing = true;
            Block pull{sx, sy, sx + (xMin ? o_.pullOff : -o_.pullOff), sy + (yMin ? o_.pullOff : -o_.pullOff), o_.seekFeed / 60.0};
            pull.homing = pull.homingEnd = true;
            state_ = State::Home;
            requestsAtHomingStart_ = statusRequests_;
            plan(seek);
            plan(pull);
            pendingHomeOk_ = true;
            return true;
        }
        if (line == "$X") {
            if (state_ == State::Alarm) {
                state_ = State::Idle;
                reply("[MSG:Caution: Unlocked]");
            }
            reply("ok");
            return true;
        }
        if (line == "$I") {
            reply("[VER:1.1h.20190825:LITHOSCAN-SIM]");
            reply("[OPT:V,15,128]");
            reply("ok");
            return true;
        }
        if (line == "$#") {
            auto coord = [&](const char* name, double x, double y) { reply(std::string("[") + name + ":" + num(x) + "," + num(y) + ",0.000]"); };
            for (int p = 0; p < 6; ++p) coord(("G5" + std::to_string(4 + p)).c_str(), wcs_[p][0], wcs_[p][1]);
            for (const char* n : {"G28", "G30"}) coord(n, 0, 0);
            coord("G92", g92_[0], g92_[1]);
            reply("[TLO:0.000]");
            reply("[PRB:0.000,0.000,0.000:0]");
            reply("ok");
            return true;
        }
        if (line == "$$") {
            reply("$10=" + std::to_string(o_.statusMask));
            reply("$13=0");
            reply("$20=" + std::string(o_.softLimits ? "1" : "0"));
            reply("$21=1");
            reply("$22=" + std::string(o_.homingRequired ? "1" : "0"));
            reply("$23=" + std::to_string(o_.homingDirMask));
            reply("$27=" + num(o_.pullOff));
            reply("$110=" + num(o_.maxFeed));
            reply("$111=" + num(o_.maxFeed));
            reply("$120=" + num(o_.accel / 3600.0));
            reply("$121=" + num(o_.accel / 3600.0));
            reply("$130=" + num(o_.xMax - o_.xMin));
            reply("$131=" + num(o_.yMax - o_.yMin));
            reply("$132=200.000");
            reply("ok");
            return true;
        }
        if (line == "$G") {
            reply("[GC:G1 G5" + std::to_string(4 + active_) + " G17 G21 " + (absolute_ ? "G90" : "G91") + " G94 M5 M9 T0 F" + num(feed_) + " S0]");
            reply("ok");
            return true;
        }
        if (line == "$N") {
            for (std::size_t i = 0; i < 2; ++i) reply("$N" + std::to_string(i) + "=" + (i < o_.startupBlocks.size() ? o_.startupBlocks[i] : ""));
            reply("ok");
            return true;
        }
        if (line.rfind("$10=", 0) == 0) {  // the only setting a host may change here
            int mask = -1;
            const auto r = std::from_chars(line.data() + 4, line.data() + line.size(), mask);
            if (r.ec != std::errc() || r.ptr != line.data() + line.size() || mask < 0 || mask > 3) { reply("error:3"); return true; }
            o_.statusMask = mask;
            reply("ok");
            return true;
        }
        if (line.rfind("$J=", 0) == 0) {
            if (state_ != State::Idle && state_ != State::Jog) { reply("error:8"); return true; }
            Words w;
            if (!w.parse(line.substr(3))) { reply("error:16"); return true; }
            bool rel = !absolute_, hasJx = false, hasJy = false;
            double jx = 0, jy = 0, f = -1;
            for (const auto& [c, v] : w.w) {
                if (c == 'G' && v == 91) rel = true;
                else if (c == 'G' && v == 90) rel = false;
                else if (c == 'G' && v == 21) {}
                else if (c == 'X') { hasJx = true; jx = v; }
                else if (c == 'Y') { hasJy = true; jy = v; }
                else if (c == 'F') f = v;
                else { reply("error:16"); return true; }
            }
            if (f <= 0) { reply("error:22"); return true; }
            if (planner_.size() >= o_.plannerBlocks) return false;
            const double sx = planner_.empty() ? x_ : planner_.back().x1, sy = planner_.empty() ? y_ : planner_.back().y1;
            const double tx = !hasJx ? sx : rel ? sx + jx : jx + wco(0) + mOff_[0];
            const double ty = !hasJy ? sy : rel ? sy + jy : jy + wco(1) + mOff_[1];
            if (o_.softLimits && !withinTravel(tx, ty)) { reply("error:15"); return true; }
            Block b{sx, sy, tx, ty, std::min(f, o_.maxFeed) / 60.0};
            b.jog = true;
            plan(b);
            if (state_ == State::Idle) state_ = State::Jog;
            reply("ok");
            return true;
        }
        reply("error:3");
        return true;
    }
    return gcodeLine(line);
}

bool GrblSim::gcodeLine(const std::string& raw) {
    std::string line;
    for (char c : raw)
        if (c != ' ' && c != '\r') line += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (state_ == State::Alarm) {
        reply("error:9");
        return true;
    }
    Words w;
    if (!w.parse(line)) { reply("error:1"); return true; }
    int motion = -1;
    bool hasX = false, hasY = false, g92 = false, g921 = false;
    int g10L = -1, g10P = -1, wcsSelect = -1;
    double vx = 0, vy = 0;
    for (const auto& [c, v] : w.w) {
        if (c == 'G') {
            if (v == 0 || v == 1) motion = static_cast<int>(v);
            else if (v == 90) absolute_ = true;
            else if (v == 91) absolute_ = false;
            else if (v == 92) g92 = true;
            else if (std::abs(v - 92.1) < 1e-9) g921 = true;
            else if (v == 10) g10L = 0;
            else if (v >= 54 && v <= 59 && v == std::floor(v)) wcsSelect = static_cast<int>(v) - 54;
            else if (v == 21 || v == 94 || v == 17) {}
            else { reply("error:20"); return true; }
        } else if (c == 'X') { hasX = true; vx = v; }
        else if (c == 'Y') { hasY = true; vy = v; }
        else if (c == 'Z') {}
        else if (c == 'F') { if (v <= 0) { reply("error:4"); return true; } feed_ = v; }
        else if (c == 'L' && g10L == 0) g10L = static_cast<int>(v);
        else if (c == 'P' && g10L >= 0) g10P = static_cast<int>(v);
        else if (c == 'M' || c == 'S' || c == 'N') {}
        else { reply("error:20"); return true; }
    }
    const double sx = planner_.empty() ? x_ : planner_.back().x1, sy = planner_.empty() ? y_ : planner_.back().y1;
    if (wcsSelect >= 0 && wcsSelect != active_) {  // G54..G59: the modal work system
        active_ = wcsSelect;
        wcoChanged_ = true;
    }
    if (g921) {  // G92.1: the G92 offset is cleared
        g92_[0] = g92_[1] = 0;
        wcoChanged_ = true;
        reply("ok");
        return true;
    }
    if (g92) {  // the parser's current position becomes the given work position
        if (hasX) g92_[0] = machine(sx, 0) - wcs_[active_][0] - vx;
        if (hasY) g92_[1] = machine(sy, 1) - wcs_[active_][1] - vy;
        wcoChanged_ = true;
        reply("ok");
        return true;
    }
    if (g10L >= 0) {  // G10 L2 Pn: the system's offset = the given values; L20: the current position = the given
        if (g10L != 2 && g10L != 20) { reply("error:28"); return true; }
        if (g10P < 0) { reply("error:28"); return true; }               // P is required
        if (g10P > 6) { reply("error:29"); return true; }               // P0 is the active system
        double* sys = wcs_[g10P == 0 ? active_ : g10P - 1];
        if (hasX) sys[0] = g10L == 2 ? vx : machine(sx, 0) - g92_[0] - vx;
        if (hasY) sys[1] = g10L == 2 ? vy : machine(sy, 1) - g92_[1] - vy;
        wcoChanged_ = true;
        reply("ok");
        return true;
    }
    if (!hasX && !hasY) {
        reply("ok");
        return true;
    }
    if (motion == -1) motion = 1;
    if (motion == 1 && feed_ <= 0) { reply("error:22"); return true; }
    if (planner_.size() >= o_.plannerBlocks) return false;
    const double tx = hasX ? (absolute_ ? vx + wco(0) + mOff_[0] : sx + vx) : sx;
    const double ty = hasY ? (absolute_ ? vy + wco(1) + mOff_[1] : sy + vy) : sy;
    if (o_.softLimits && !withinTravel(tx, ty)) {
        // Soft limit (GRBL's limits_soft_check): motion stops (a feed hold, here at once), the
        // position is kept, and the alarm is critical; the reset then answers this line.
        alarm(2, true);
        strayOk_ = true;
        return true;
    }
    plan(Block{sx, sy, tx, ty, std::min(motion == 0 ? o_.seekFeed : feed_, o_.maxFeed) / 60.0});
    if (state_ == State::Idle) state_ = State::Run;
    reply("ok");
    return true;
}

void GrblSim::plan(Block b) {
    b.length = std::hypot(b.x1 - b.x0, b.y1 - b.y0);
    const double v = b.feed, a = o_.accel;
    if (b.length < 1e-9) {
        b.duration = 0;
    } else if (v * v / a >= b.length) {  // triangle: never reaches the feed
        b.vPeak = std::sqrt(a * b.length);
        b.tAcc = b.vPeak / a;
        b.duration = 2 * b.tAcc;
    } else {
        b.vPeak = v;
        b.tAcc = v / a;
        b.duration = 2 * b.tAcc + (b.length - v * v / a) / v;
    }
    planner_.push_back(b);
}

double GrblSim::along(const Block& b, double t) const {
    const double a = o_.accel;
    if (t <= 0) return 0;
    if (t >= b.duration) return b.length;
    if (t < b.tAcc) return 0.5 * a * t * t;
    const double sAcc = 0.5 * a * b.tAcc * b.tAcc;
    const double tCruise = b.duration - 2 * b.tAcc;
    if (t < b.tAcc + tCruise) return sAcc + b.vPeak * (t - b.tAcc);
    const double td = b.duration - t;
    return b.length - 0.5 * a * td * td;
}

void GrblSim::advance(double dt) {
    // The main loop serves one report for every '?' that came since the last; none while
    // homing or halted by a critical alarm.
    if (statusWanted_ && !pendingHomeOk_ && !critical_ && t_ - lastReport_ >= o_.reportInterval) {
        statusWanted_ = false;
        lastReport_ = t_;
        statusReport();
    }
    if (state_ == State::Hold || state_ == State::Alarm) {
        t_ += dt;
        return;
    }
    while (dt > 0 && !planner_.empty()) {
        Block& b = planner_.front();
        if (o_.resetAfter >= 0 && !resetFired_ && t_ >= o_.resetAfter && !b.homing) {
            resetFired_ = true;  // the controller's reset button, or another program's 0x18
            if (note_) note_("fault: the controller is reset in the middle of a move");
            reset();
            return;
        }
        if (o_.alarmAfter >= 0 && !alarmFired_ && t_ >= o_.alarmAfter && !b.homing) {
            alarmFired_ = true;
            alarm(1, true);  // a hard limit in the middle of a move
            return;
        }
        const double use = std::min(dt, b.duration - b.elapsed);
        const double s0 = along(b, b.elapsed);
        b.elapsed += use;
        const double s1 = along(b, b.elapsed);
        t_ += use;
        dt -= use;
        const double px = x_, py = y_;
        if (b.length > 0) {
            x_ = b.x0 + (b.x1 - b.x0) * (s1 / b.length);
            y_ = b.y0 + (b.y1 - b.y0) * (s1 / b.length);
        }
        if (segment_ && (s1 != s0)) segment_(MotionSegment{px, py, x_, y_, t_});
        if (limitPressed_ && s1 != s0) {
            // Leaving a pressed switch changes its pin: outside homing (whose pull-off is meant
            // to release it) GRBL takes any limit pin change for a hard limit.
            limitPressed_ = false;
            if (!b.homing) {
                if (note_) note_("the carriage left the pressed limit switch outside homing: ALARM:1");
                alarm(1, true);
                return;
            }
        }
        if (b.elapsed >= b.duration) {
            x_ = b.x1;
            y_ = b.y1;
            const bool homed = b.homingEnd;
            planner_.pop_front();
            if (homed) {
                homed_ = true;
                // The travel is -max_travel..0 in machine coordinates, and the carriage stands
                // $27 inside it: at -$27 towards a maximum-end switch, $27 - max_travel towards
                // a minimum-end one. Both put the board frame's maximum at machine 0.
                mOff_[0] = o_.xMax;
                mOff_[1] = o_.yMax;
                pendingHomeOk_ = false;
                state_ = State::Idle;
                if (note_) note_(std::to_string(statusRequests_ - requestsAtHomingStart_) + " status requests during homing, none answered");
                runStartupBlocks();  // GRBL runs them after a successful homing cycle
                reply("ok");
                processLines();
            }
        }
    }
    if (planner_.empty()) {
        if (state_ == State::Run || state_ == State::Jog || state_ == State::Home) state_ = State::Idle;
        t_ += dt;
    }
    processLines();  // room in the planner again
}

}  // namespace lithoscan::sim
