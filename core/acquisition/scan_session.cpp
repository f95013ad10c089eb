#include "acquisition/scan_session.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "acquisition/byte_buffer.h"
#include "acquisition/grbl_client.h"
#include "acquisition/head_model.h"
#include "acquisition/journal.h"
#include "acquisition/sensor_client.h"
#include "acquisition/transport.h"
#include "acquisition/work_frame.h"
#include "base/error.h"

namespace lithoscan::acq {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// Where a profile belongs: line, trigger, head.
struct Key {
    int line;
    std::int64_t k;
    int head;
    auto operator<=>(const Key&) const = default;
};

// The link went down in the middle of something: reconnect and carry on.
struct LinkLost {
    std::string why;
};

nlohmann::json planJson(const ScanPlan& p) {
    return {{"format", "lithoscan-scan-session"},
            {"version", 1},
            {"region", {p.region.x0, p.region.y0, p.region.x1, p.region.y1}},
            {"pitch_mm", p.pitch},
            {"lateral_step", p.lateralStep},
            {"head_mask", p.headMask},
            {"lines", p.lines.size()},
            {"profiles_expected", p.profilesExpected()},
            {"journal", "journal.lsj"}};
}

std::vector<std::uint8_t> u32(std::uint32_t v) {
    std::vector<std::uint8_t> b;
    ByteWriter(b).put(v);
    return b;
}

}  // namespace

const char* sessionStateName(SessionState s) noexcept {
    switch (s) {
        case SessionState::Disconnected: return "disconnected";
        case SessionState::Connected: return "connected";
        case SessionState::Homed: return "homed";
        case SessionState::Calibrated: return "calibrated";
        case SessionState::Scanning: return "scanning";
        case SessionState::Paused: return "paused";
        case SessionState::Done: return "done";
        case SessionState::Failed: return "failed";
    }
    return "?";
}

struct ScanSession::Impl {
    SessionOptions opt;
    ScanPlan plan;
    SessionStats stats;
    std::atomic<SessionState> state{SessionState::Disconnected};
    std::atomic<bool> pauseWanted{false};
    std::function<void(const SessionProgress&)> progressFn;
    std::function<void(const SessionFrame&)> frameFn;
    std::function<void(const HelloReply&)> helloFn;
    std::function<void(std::string_view)> logFn;
    std::stop_token stop;

    std::unique_ptr<Transport> motionLink, sensorLink;
    std::unique_ptr<GrblClient> grbl;
    std::unique_ptr<SensorClient> sensors;
    std::unique_ptr<JournalWriter> journal;
    HelloReply hello;
    bool haveHello = false;
    std::map<int, std::string> controllerSettings;  // `$$` at connect, kept in the journal's header
    std::map<std::string, std::string> controllerOffsets;  // `$#` at connect, before the session's own frame
    bool originFromStart = false;                    // no homing: the origin is where the carriage stood

    std::map<Key, std::vector<std::uint8_t>> frames;  // PROFILE payloads by place
    std::map<std::int32_t, int> lineOfY;
    std::vector<bool> lineDone;
    int currentLine = -1;
    Clock::time_point runStart, lastProgress;
    std::size_t framesAtStart = 0;

    void log(const std::string& s) {
        if (logFn) logFn(s);
    }
    void setState(SessionState s, const std::string& msg = {}) {
        state = s;
        report(msg.empty() ? sessionStateName(s) : msg, true);
    }
    void report(const std::string& msg, bool force = false) {
        const auto now = Clock::now();
        if (!force && now - lastProgress < milliseconds(250)) return;
        lastProgress = now;
        if (!progressFn) return;
        SessionProgress p;
        p.state = state;
        p.linesTotal = static_cast<int>(plan.lines.size());
        p.linesDone = static_cast<int>(std::count(lineDone.begin(), lineDone.end(), true));
        p.profiles = frames.size();
        p.profilesExpected = plan.profilesExpected();
        p.fraction = p.profilesExpected ? static_cast<double>(p.profiles) / static_cast<double>(p.profilesExpected) : 1.0;
        const double secs = std::chrono::duration<double>(now - runStart).count();
        const std::size_t gained = frames.size() - framesAtStart;
        if (gained > 0 && secs > 1.0)
            p.secondsLeft = static_cast<double>(p.profilesExpected - p.profiles) / (static_cast<double>(gained) / secs);
        p.message = msg;
        progressFn(p);
    }
    void checkStop() {
        if (stop.stop_requested()) throw Cancelled();
    }

    // ---- The session folder ----------------------------------------------------------------

    void openFolder() {
        std::error_code ec;
        std::filesystem::create_directories(opt.sessionDir, ec);
        if (ec) throw IoError(opt.sessionDir, "cannot create the session folder: " + ec.message());
        const auto planPath = opt.sessionDir / "session.json";
        const auto journalPath = opt.sessionDir / "journal.lsj";
        const nlohmann::json wanted = planJson(plan);
        if (opt.resume) {
            std::ifstream f(planPath);
            if (!f) throw IoError(planPath, "no session to resume here (session.json is missing)");
            nlohmann::json have;
            try {
                have = nlohmann::json::parse(f);
            } catch (const nlohmann::json::exception& e) {
                throw IoError(planPath, std::string("damaged session description: ") + e.what());
            }
            if (have.value("region", nlohmann::json()) != wanted["region"] || have.value("pitch_mm", 0.0) != plan.pitch)
                throw InvalidArgument("the session in " + opt.sessionDir.string() + " was planned with region " +
                                      have.value("region", nlohmann::json()).dump() + " and pitch " +
                                      std::to_string(have.value("pitch_mm", 0.0)) + " mm: resume it with the same --region and --pitch");
            if (std::filesystem::exists(journalPath)) loadJournal(journalPath);
            journal = std::make_unique<JournalWriter>(journalPath, false);
            stats.journalTruncatedBytes = journal->truncatedBytes();
            if (journal->truncatedBytes())
                log("journal: dropped a torn tail of " + std::to_string(journal->truncatedBytes()) + " bytes");
        } else {
            if (std::filesystem::exists(journalPath))
                throw InvalidArgument(opt.sessionDir.string() + " already holds a scan session: use --resume to continue it, "
                                      "or choose another folder");
            std::ofstream f(planPath);
            f << wanted.dump(2) << "\n";
            if (!f) throw IoError(planPath, "cannot write the session description");
            f.close();
            journal = std::make_unique<JournalWriter>(journalPath, true);
        }
    }

    void loadJournal(const std::filesystem::path& path) {
        const auto r = readJournal(path);
        for (const auto& e : r.entries) {
            if (e.type == JournalRecord::Header) {
                auto j = nlohmann::json::parse(std::string(e.payload.begin(), e.payload.end()), nullptr, false);
                if (!j.is_discarded() && j.contains("hello_hex")) {
                    std::vector<std::uint8_t> b;
                    const std::string hex = j["hello_hex"];
                    for (std::size_t i = 0; i + 1 < hex.size(); i += 2) b.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
                    auto h = HelloReply::decode(b);
                    if (parsedOk(h)) {
                        hello = std::get<HelloReply>(h);
                        haveHello = true;
                        if (helloFn) helloFn(hello);
                    }
                }
            } else if (e.type == JournalRecord::Profile && e.payload.size() > 4) {
                ByteReader rd(e.payload);
                const auto line = static_cast<int>(rd.get<std::uint32_t>());
                auto p = ProfileMessage::decode(rd.rest());
                if (!parsedOk(p) || line < 0 || line >= static_cast<int>(plan.lines.size())) continue;
                const auto& m = std::get<ProfileMessage>(p);
                const Key key{line, m.encoderXUm / static_cast<std::int64_t>(plan.pitchUm), m.head};
                frames.emplace(key, std::vector<std::uint8_t>(rd.rest().begin(), rd.rest().end()));
            } else if (e.type == JournalRecord::LineDone && e.payload.size() == 4) {
                ByteReader rd(e.payload);
                const auto line = rd.get<std::uint32_t>();
                if (line < lineDone.size()) lineDone[line] = true;
            }
        }
        stats.resumedProfiles = frames.size();
        log("resuming: " + std::to_string(frames.size()) + " profiles and " +
            std::to_string(std::count(lineDone.begin(), lineDone.end(), true)) + " complete lines in the journal");
    }

    // ---- Links -------------------------------------------------------------------------------

    std::unique_ptr<Transport> open(const std::string& port, const char* what) {
        auto r = openTransport(port);
        if (auto* e = std::get_if<OpenError>(&r)) throw Error(std::string("cannot open the ") + what + " port: " + e->message);
        return std::move(std::get<std::unique_ptr<Transport>>(r));
    }

    // Adds the sensor link's counters to the session's, once per connection.
    void foldSensorStats() {
        if (!sensors) return;
        stats.streamDuplicates += sensors->stats().duplicates;
        stats.resendRecovered += sensors->stats().recovered;
        stats.decodeErrors += sensors->stats().decodeErrors;
    }

    void closeLinks() {
        foldSensorStats();
        sensors.reset();
        grbl.reset();
        if (motionLink) motionLink->close();
        if (sensorLink) sensorLink->close();
        motionLink.reset();
        sensorLink.reset();
        state = SessionState::Disconnected;
    }

    // Connects, homes and configures. Throws Error (wrong device, no answer) or LinkLost.
    void connect() {
        motionLink = open(opt.motionPort, "motion");
        sensorLink = open(opt.sensorsPort, "sensor hub");
        GrblOptions go;
        go.bannerTimeout = opt.bannerTimeout;
        grbl = std::make_unique<GrblClient>(*motionLink, go);
        grbl->onPushedLine([this](std::string_view l) {
            if (l.starts_with("[MSG:") || l.starts_with("ALARM:")) log("motion: " + std::string(l));
        });
        if (auto f = grbl->connect()) {
            if (f.kind == GrblFailure::Kind::Disconnected) throw LinkLost{f.message};
            // A silent "controller" may be the sensor hub, which says nothing before a HELLO.
            SensorClientOptions probe;
            probe.helloAttempts = 1;
            probe.replyTimeout = milliseconds(400);
            SensorClient hub(*motionLink, probe);
            if (!hub.connect())
                throw Error("the device on the motion port " + opt.motionPort + " is a sensor hub (" + hub.hello().deviceId +
                            "), not the GRBL controller: the --motion and --sensors ports look swapped");
            throw Error(f.message + " (port " + opt.motionPort + ")");
        }
        SensorClientOptions so;
        so.portName = opt.sensorsPort;
        sensors = std::make_unique<SensorClient>(*sensorLink, so);
        sensors->onProfile([this](std::uint32_t, const ProfileMessage& p) { keep(p); });
        if (auto f = sensors->connect()) {
            if (f.kind == SensorFailure::Kind::Disconnected) throw LinkLost{f.message};
            throw Error(f.message);
        }
        if (haveHello && hello.deviceId != sensors->hello().deviceId)
            throw Error("the sensor hub on " + opt.sensorsPort + " is " + sensors->hello().deviceId + ", but this session was started with " +
                        hello.deviceId + ": a session must be finished on the gantry that began it");
        setState(SessionState::Connected, "connected: GRBL " + grbl->version() + ", sensor hub " + sensors->hello().deviceId +
                                              " (" + sensors->hello().firmware + ")");
        establishOrigin();
        ConfigMessage cfg;
        cfg.pitchUm = plan.pitchUm;
        cfg.lateralStep = plan.lateralStep;
        cfg.headMask = plan.headMask;
        if (auto f = sensors->configure(cfg)) {
            if (f.kind == SensorFailure::Kind::Disconnected) throw LinkLost{f.message};
            throw Error(f.message);
        }
        if (sensors->config().pitchUm != plan.pitchUm || sensors->config().lateralStep != plan.lateralStep)
            throw Error("the sensor hub cannot scan at this pitch (it applied " + std::to_string(sensors->config().pitchUm) + " um)");
        if (!haveHello) {
            hello = sensors->hello();
            haveHello = true;
            if (helloFn) helloFn(hello);
            std::string hex;
            char b[3];
            for (auto c : hello.encode()) {
                std::snprintf(b, sizeof b, "%02x", c);
                hex += b;
            }
            nlohmann::json settings = nlohmann::json::object();
            for (const auto& [n, v] : controllerSettings) settings["$" + std::to_string(n)] = v;
            nlohmann::json offsets = nlohmann::json::object();
            for (const auto& [n, v] : controllerOffsets) offsets[n] = v;
            const nlohmann::json h = {{"device_id", hello.deviceId}, {"firmware", hello.firmware}, {"hello_hex", hex},
                                      {"plan", planJson(plan)}, {"grbl", grbl->version()}, {"grbl_settings", settings}, {"grbl_offsets", offsets},
                                      {"origin", originFromStart ? "start position" : "homed"}};
            const std::string s = h.dump();
            journal->append(JournalRecord::Header, std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
            journal->sync();
        }
        setState(SessionState::Calibrated, "factory calibration of heads A-D received");
    }

    bool settingOn(int n) const {
        const auto it = controllerSettings.find(n);
        return it != controllerSettings.end() && std::atof(it->second.c_str()) != 0;
    }

    // Where the board's origin comes from. GRBL homes only with $22=1 (GRBL's default is 0, for
    // machines without limit switches, and `$H` is then error:5): with homing, `$H` (GRBL boots
    // into the homing lock, and a reconnect may have lost the position); without, the session
    // stops and explains unless noHoming asks for the start position as the origin, which a
    // G92 offset sets (volatile in GRBL 1.1: a reset or power cycle clears it).
    void establishOrigin() {
        auto s = grbl->readSettings(milliseconds(3000));
        if (!s) {
            if (grbl->failure()) throw LinkLost{grbl->failure().message};
            throw Error("motion controller: no answer to '$$' (its settings) within 3 s (port " + opt.motionPort + ")");
        }
        controllerSettings = std::move(*s);
        if (!controllerSettings.count(22))
            throw Error("motion controller: its settings ('$$') have no $22 (homing): is it a GRBL 1.1 controller?");
        auto o = grbl->readOffsets(milliseconds(3000));
        if (!o) {
            if (grbl->failure()) throw LinkLost{grbl->failure().message};
            throw Error("motion controller: no answer to '$#' (its work offsets) within 3 s (port " + opt.motionPort + ")");
        }
        controllerOffsets = std::move(*o);
        grbl->setReportsInInches(settingOn(13));
        // A limit switch still pressed (a hard limit hit before the controller was switched off;
        // GRBL says [MSG:Check Limits] and reports Pn:X/Y/Z): homing starts from a switch and
        // backs off it, but any other move off it is a pin change GRBL takes for a hard limit.
        const auto now = grbl->queryStatus(milliseconds(1000));
        const std::string pressed = now ? limitPins(now->pins) : std::string();
        if (settingOn(22)) {
            if (opt.noHoming) log("homing is enabled on the controller ($22=1): homing anyway, --no-homing is for controllers without it");
            if (!pressed.empty()) log("motion: a limit switch is pressed (Pn:" + pressed + "): homing starts from it and backs off it");
            const double travelX = setting(130), travelY = setting(131);
            if (!(travelX > 0 && travelY > 0))
                throw Error("motion controller: its settings give no travel ($130, $131), so the board cannot be placed in it");
            if (opt.checkTravel)
                if (auto why = travelProblem(plan, travelX, travelY, opt.boardInset)) throw Error(*why);
            home();
            // After homing the machine frame runs -max_travel..0 and the board's corner is at
            // boardInset - max_travel, whichever way $23 homed. A G92 offset (volatile: it
            // leaves the G54 that other programs keep in EEPROM alone) makes the work frame the
            // board's.
            setWorkFrame(opt.boardInset - travelX, opt.boardInset - travelY);
            markOrigin("homed");
            setState(SessionState::Homed, "homed");
            return;
        }
        if (!opt.noHoming)
            throw Error("motion controller: homing is disabled ($22=0), so the gantry cannot find the board's origin by itself. "
                        "If it has limit switches, enable homing with $22=1; if not, place the carriage at the board's corner (0, 0) "
                        "and scan with --no-homing, which takes that position as the origin");
        if (!pressed.empty())
            throw Error("motion controller: a limit switch is pressed (Pn:" + pressed + "), and without homing ($22=0) the gantry "
                        "cannot move off it: GRBL would take the switch opening for a hard limit (ALARM:1). Switch the controller "
                        "off, move the carriage off the switch by hand to the board's corner, and scan again; nothing was moved");
        if (const auto st = grbl->queryStatus(milliseconds(1000)); st && st->state == GrblState::Alarm)
            if (auto f = grbl->unlock()) throw Error("motion controller: " + f.message);
        grbl->clearAlarm();
        const auto here = grbl->queryStatus(milliseconds(1000));
        if (!here) throw Error("motion controller: no status report within 1 s (port " + opt.motionPort + ")");
        setWorkFrame(here->mpos[0], here->mpos[1]);  // the start position is the board's corner
        originFromStart = true;
        markOrigin("start position");
        log("homing is disabled ($22=0): the carriage's start position is the board's origin (0, 0); session.json says so, "
            "and the calibration of this session must not be reused after the gantry is switched off");
        setState(SessionState::Homed, "origin at the start position (no homing)");
    }

    // The limit pins among a report's Pn: letters (X, Y, Z; P probe, D door, H hold ... are not).
    static std::string limitPins(const std::string& pins) {
        std::string out;
        for (const char c : pins)
            if (c == 'X' || c == 'Y' || c == 'Z') out += c;
        return out;
    }

    double setting(int n) const {
        const auto it = controllerSettings.find(n);
        return it == controllerSettings.end() ? 0.0 : std::atof(it->second.c_str());
    }

    // The board frame as the work frame (work_frame.h), its corner at machine position (x0, y0).
    void setWorkFrame(double x0, double y0) {
        if (auto f = setBoardWorkFrame(*grbl, x0, y0, milliseconds(3000))) {
            if (f.kind == GrblFailure::Kind::Disconnected) throw LinkLost{f.message};
            if (auto a = grbl->alarm()) stopOnAlarm(*a);
            throw Error(f.message);
        }
        char b[160];
        std::snprintf(b, sizeof b, "work frame: the board's corner is at machine position %.3f, %.3f (WCO checked)", x0, y0);
        log(b);
    }

    // session.json says where the origin came from: "homed", or "start position" (no homing),
    // whose calibration does not survive a power cycle.
    void markOrigin(const std::string& how) {
        const auto path = opt.sessionDir / "session.json";
        nlohmann::json j;
        {
            std::ifstream f(path);
            j = nlohmann::json::parse(f, nullptr, false);
        }
        if (j.is_discarded() || !j.is_object()) return;  // openFolder wrote or checked it: nothing to mark on
        if (j.value("origin", std::string()) == how) return;
        j["origin"] = how;
        j["calibration_reusable_after_power_cycle"] = how == "homed";
        std::ofstream f(path);
        f << j.dump(2) << "\n";
        if (!f) throw IoError(path, "cannot write the session description");
    }

    // $H while pumping the sensor link too: homing can take many seconds, and a hub link
    // left unread that long would count as lost.
    void home() {
        grbl->clearAlarm();
        const auto id = grbl->send("$H");
        const auto deadline = Clock::now() + opt.homingTimeout;
        for (;;) {
            checkStop();
            pumpBoth(milliseconds(2));
            if (auto r = grbl->waitReply(id, milliseconds(0))) {
                if (!r->ok) {
                    if (grbl->failure()) throw LinkLost{grbl->failure().message};
                    throw Error("motion controller: homing: " + r->message);
                }
                break;
            }
            if (Clock::now() > deadline)
                throw Error("motion controller: homing did not finish within " + std::to_string(opt.homingTimeout.count()) + " s");
        }
        waitIdle();
    }

    void reconnect(const std::string& why) {
        if (originFromStart)
            throw Error("lost the link to the gantry during a scan without homing (" + why + "): the controller's reset took the "
                        "origin with it. The journal is kept: put the carriage back at the board's corner and resume with "
                        "--resume --no-homing, or check the cables");
        if (static_cast<int>(stats.reconnects) >= opt.maxReconnects)
            throw Error("lost the link to the gantry " + std::to_string(stats.reconnects + 1) + " times in this session (" + why +
                        "): check the cables and the controllers' power. The journal is kept: resume with --resume");
        log("link lost: " + why + "; reconnecting");
        ++stats.reconnects;
        closeLinks();
        Backoff backoff;
        const auto deadline = Clock::now() + opt.reconnectTimeout;
        std::string last = why;
        for (;;) {
            checkStop();
            if (Clock::now() >= deadline)
                throw Error("lost the gantry and could not reconnect within " + std::to_string(opt.reconnectTimeout.count()) +
                            " s: " + last + ". The journal is kept: resume with --resume");
            const auto wait = backoff.next();
            const auto until = Clock::now() + wait;
            while (Clock::now() < until) {
                checkStop();
                std::this_thread::sleep_for(std::min<Clock::duration>(until - Clock::now(), milliseconds(50)));
            }
            try {
                connect();
                log("reconnected after " + std::to_string(backoff.attempts()) + " attempts");
                return;
            } catch (const LinkLost& l) {
                last = l.why;
            } catch (const Error& e) {
                last = e.what();  // e.g. the port is not back yet
            }
            closeLinks();
        }
    }

    // ---- Frames ------------------------------------------------------------------------------

    void keep(const ProfileMessage& p) {
        const auto it = lineOfY.find(p.encoderYUm);
        if (it == lineOfY.end() || p.encoderXUm % static_cast<std::int32_t>(plan.pitchUm) != 0) {
            ++stats.outsidePlan;
            return;
        }
        const ScanLine& line = plan.lines[static_cast<std::size_t>(it->second)];
        const std::int64_t k = p.encoderXUm / static_cast<std::int64_t>(plan.pitchUm);
        if (k < line.kFirst || k > line.kLast || !(plan.headMask & (1u << p.head))) {
            ++stats.outsidePlan;
            return;
        }
        const Key key{line.index, k, p.head};
        if (frames.count(key)) {
            ++stats.duplicatesDropped;  // the same place measured again (a rescan) or sent twice
            return;
        }
        ProfileMessage clean = p;
        clean.flags = 0;  // a retransmission is the same profile
        auto payload = clean.encode();
        auto rec = u32(static_cast<std::uint32_t>(line.index));
        rec.insert(rec.end(), payload.begin(), payload.end());
        journal->append(JournalRecord::Profile, rec);
        frames.emplace(key, std::move(payload));
        ++stats.profiles;
        if (frameFn) frameFn(SessionFrame{line.index, k, std::move(clean)});
        report("scanning line " + std::to_string(line.index + 1) + " of " + std::to_string(plan.lines.size()));
    }

    std::size_t missingOn(const ScanLine& l) const {
        const std::size_t have = static_cast<std::size_t>(std::distance(frames.lower_bound(Key{l.index, INT64_MIN, 0}),
                                                                        frames.lower_bound(Key{l.index + 1, INT64_MIN, 0})));
        return plan.profilesPerLine(l) - have;
    }

    // ---- Motion ------------------------------------------------------------------------------

    void pumpBoth(milliseconds t) {
        if (!sensors->pump(t)) throw LinkLost{sensors->failure().message};
        if (!grbl->pump(milliseconds(0))) throw LinkLost{grbl->failure().message};
        if (auto a = grbl->alarm()) stopOnAlarm(*a);
    }

    // An alarm stops the scan at once, whatever was waiting: after a critical one (hard or
    // soft limit) GRBL answers nothing until a reset, so waiting for an `ok` or a status report
    // would look like a lost link and end in reconnecting and homing into the same alarm.
    // The controller is reset and unlocked as GRBL requires (0x18, banner, $X), bounded; the
    // journal stays as it is, resumable. The message names the alarm ("ALARM:2, soft limit")
    // so that the curator, and the desktop app's advice, know what happened.
    [[noreturn]] void stopOnAlarm(int code) {
        const std::string what = code > 0 ? "ALARM:" + std::to_string(code) : std::string("alarm");
        const std::string text = code > 0 ? grblAlarmText(code) : std::string("the motion controller went into its alarm state");
        log("motion: " + what + " (" + grblAlarmName(code) + "): stopping the scan");
        sensors->stop();
        std::string after;
        if (auto f = grbl->resetAfterAlarm(opt.alarmResetTimeout)) {
            after = " The controller could not be reset and unlocked (" + f.message + "): reset it by hand.";
        } else {
            after = " The controller was reset and unlocked";
            after += code == 1 || code == 3 ? "; its position is lost, so the next scan homes it first." : ".";
        }
        throw Error("motion controller: " + what + ": " + text + "." + after +
                    " The journal is kept: after checking the gantry, resume with --resume");
    }

    // Returns true when the session was paused (the carriage stood still meanwhile).
    bool handlePause() {
        if (!pauseWanted) return false;
        grbl->feedHold();
        setState(SessionState::Paused, "paused");
        while (pauseWanted) {
            checkStop();
            pumpBoth(milliseconds(20));
        }
        grbl->cycleStart();
        setState(SessionState::Scanning, "resumed");
        return true;
    }

    // Waits until the moves sent are done and the machine is at rest (GrblClient::atRest: Idle
    // in a report newer than the last answer, at the move's target), pumping the sensor link and
    // polling status at the client's fixed rate; reports are never counted against requests, as
    // GRBL merges them. The deadline moves with the carriage: it fails only after 15 s without
    // progress.
    void waitIdle() {
        auto lastMove = Clock::now();
        double lx = 1e300, ly = 1e300;
        for (;;) {
            checkStop();
            if (handlePause()) lastMove = Clock::now();  // standing still while paused is no stall
            pumpBoth(milliseconds(2));
            if (grbl->atRest()) return;
            if (!grbl->pollStatus()) throw LinkLost{grbl->failure().message};
            if (const auto& st = grbl->lastStatus()) {
                if (st->mpos[0] != lx || st->mpos[1] != ly) {
                    lx = st->mpos[0];
                    ly = st->mpos[1];
                    lastMove = Clock::now();
                }
            }
            if (Clock::now() - lastMove > std::chrono::seconds(15)) throw LinkLost{"the gantry reports no progress for 15 s"};
        }
    }

    void move(double x, double y, double feed) {
        const auto id = grbl->moveTo(x, y, feed);
        const auto deadline = Clock::now() + std::chrono::seconds(15);
        for (;;) {
            checkStop();
            pumpBoth(milliseconds(2));
            if (auto r = grbl->waitReply(id, milliseconds(0))) {
                if (!r->ok) {
                    if (grbl->failure()) throw LinkLost{grbl->failure().message};
                    if (auto a = grbl->alarm()) stopOnAlarm(*a);
                    throw Error("motion controller refused a move: " + r->message);
                }
                break;
            }
            if (Clock::now() > deadline) throw LinkLost{"the motion controller did not acknowledge a move"};
        }
        waitIdle();
    }

    void scanLine(const ScanLine& l) {
        currentLine = l.index;
        const double y = l.yUm * 1e-3;
        const double xa = l.kFirst * plan.pitch - plan.runup, xb = l.kLast * plan.pitch + plan.runup;
        const double from = l.forward ? xa : xb, to = l.forward ? xb : xa;
        move(from, y, opt.travelFeed);
        if (auto f = sensors->start()) {
            if (f.kind == SensorFailure::Kind::Disconnected) throw LinkLost{f.message};
            throw Error(f.message);
        }
        move(to, y, opt.scanFeed);
        if (auto f = sensors->stop()) {
            if (f.kind == SensorFailure::Kind::Disconnected) throw LinkLost{f.message};
            throw Error(f.message);
        }
        // Let RESEND recover what the line lost before judging it.
        const std::uint32_t mark = sensors->lastMark();
        const auto deadline = Clock::now() + std::chrono::seconds(3);
        while (!sensors->settled(mark) && Clock::now() < deadline) pumpBoth(milliseconds(5));
        const auto lost = sensors->takeLost();
        if (!lost.empty()) log(std::to_string(lost.size()) + " profiles could not be recovered by RESEND: the line is rescanned");
    }

    void run() {
        runStart = lastProgress = Clock::now();
        framesAtStart = frames.size();
        int reconnectsHere = 0;
        for (;;) {
            try {
                connect();
                break;
            } catch (const LinkLost& l) {
                if (++reconnectsHere > 3) throw Error("cannot talk to the gantry: " + l.why);
                closeLinks();
            }
        }
        setState(SessionState::Scanning, "scanning: " + plan.describe());
        for (const ScanLine& l : plan.lines) {
            int attempts = 0;
            while (!lineDone[static_cast<std::size_t>(l.index)]) {
                checkStop();
                const std::size_t missing = missingOn(l);
                if (missing == 0) {
                    journal->append(JournalRecord::LineDone, u32(static_cast<std::uint32_t>(l.index)));
                    journal->sync();
                    lineDone[static_cast<std::size_t>(l.index)] = true;
                    report("line " + std::to_string(l.index + 1) + " of " + std::to_string(plan.lines.size()) + " complete", true);
                    break;
                }
                if (attempts >= opt.maxLineAttempts)
                    throw Error("line " + std::to_string(l.index + 1) + " still misses " + std::to_string(missing) + " profiles after " +
                                std::to_string(attempts) + " scans; the journal is kept: resume with --resume");
                if (attempts > 0) {
                    ++stats.rescans;
                    log("line " + std::to_string(l.index + 1) + ": " + std::to_string(missing) + " profiles missing, rescanning");
                }
                ++attempts;
                try {
                    scanLine(l);
                } catch (const LinkLost& lost) {
                    --attempts;  // the link, not the line, failed
                    reconnect(lost.why);
                    setState(SessionState::Scanning, "scanning again from line " + std::to_string(l.index + 1));
                }
            }
        }
        journal->append(JournalRecord::SessionDone, {});
        journal->sync();
        state = SessionState::Done;
        report("done: " + std::to_string(frames.size()) + " profiles", true);
    }
};

ScanSession::ScanSession(SessionOptions options) : d_(std::make_unique<Impl>()) {
    d_->opt = std::move(options);
    d_->plan = planRaster(d_->opt.region, PlanOptions{d_->opt.pitch});
    for (const auto& l : d_->plan.lines) d_->lineOfY[l.yUm] = l.index;
    d_->lineDone.assign(d_->plan.lines.size(), false);
}

ScanSession::~ScanSession() = default;

void ScanSession::onProgress(std::function<void(const SessionProgress&)> f) { d_->progressFn = std::move(f); }
void ScanSession::onFrame(std::function<void(const SessionFrame&)> f) { d_->frameFn = std::move(f); }
void ScanSession::onHello(std::function<void(const HelloReply&)> f) { d_->helloFn = std::move(f); }
void ScanSession::onLog(std::function<void(std::string_view)> f) { d_->logFn = std::move(f); }
void ScanSession::pause() { d_->pauseWanted = true; }
void ScanSession::resume() { d_->pauseWanted = false; }
SessionState ScanSession::state() const noexcept { return d_->state; }
const ScanPlan& ScanSession::plan() const noexcept { return d_->plan; }
const SessionStats& ScanSession::stats() const noexcept { return d_->stats; }

void ScanSession::run(std::stop_token stop) {
    d_->stop = std::move(stop);
    try {
        d_->openFolder();
        d_->run();
        d_->closeLinks();
        d_->state = SessionState::Done;
    } catch (const Cancelled&) {
        // Feed hold, then a reset once the hold is complete: the planner is emptied, so
        // nothing moves on later, and GRBL keeps its position.
        if (d_->grbl)
            if (auto f = d_->grbl->stopKeepingPosition(std::chrono::seconds(3))) d_->log("stopping the gantry: " + f.message);
        if (d_->sensors) d_->sensors->stop();
        d_->closeLinks();
        d_->state = SessionState::Failed;
        throw;
    } catch (const LinkLost& l) {
        d_->closeLinks();
        d_->state = SessionState::Failed;
        throw Error("lost the gantry: " + l.why);
    } catch (...) {
        d_->closeLinks();
        d_->state = SessionState::Failed;
        throw;
    }
}

PointCloud ScanSession::points() const {
    PointCloud cloud;
    cloud.enableHeads();
    if (!d_->haveHello) return cloud;
    std::array<HeadGeometry, 4> g;
    for (int h = 0; h < 4; ++h) g[h] = geometryFromCalibration(d_->hello.heads[static_cast<std::size_t>(h)]);
    for (const auto& [key, payload] : d_->frames) {
        auto p = ProfileMessage::decode(payload);
        if (!parsedOk(p)) continue;
        const auto& m = std::get<ProfileMessage>(p);
        const auto& cal = d_->hello.heads[m.head];
        profileToPoints(m, g[m.head], cal.nativeSpacingUm * 1e-3 * d_->plan.lateralStep, cloud);
    }
    return cloud;
}

JournalSummary summariseJournal(const std::filesystem::path& sessionDir) {
    const auto r = readJournal(sessionDir / "journal.lsj");
    JournalSummary s;
    std::map<std::tuple<std::uint32_t, std::int32_t, std::int32_t, int>, int> seen;
    for (const auto& e : r.entries) {
        if (e.type == JournalRecord::Profile && e.payload.size() > 4) {
            ByteReader rd(e.payload);
            const auto line = rd.get<std::uint32_t>();
            auto p = ProfileMessage::decode(rd.rest());
            if (!parsedOk(p)) continue;
            const auto& m = std::get<ProfileMessage>(p);
            if (seen[{line, m.encoderXUm, m.encoderYUm, m.head}]++) ++s.duplicates;
            else ++s.profiles;
        } else if (e.type == JournalRecord::LineDone) {
            ++s.linesDone;
        } else if (e.type == JournalRecord::SessionDone) {
            s.complete = true;
        }
    }
    return s;
}

}  // namespace lithoscan::acq
