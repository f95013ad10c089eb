// The simulator's pieces (app/gantry-sim) without pseudo-terminals: the optics measure a
// sphere of known size where both laser and camera see it, the motion controller behaves as
// GRBL 1.1 for the GRBL client, and the hub and the sensor client recover every profile
// through drops, duplicates and corruption.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <thread>

#include "acquisition/grbl_client.h"
#include "acquisition/sensor_client.h"
#include "fake_transport.h"
#include "test_support.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include "gantry-sim/sim_hub.h"
#include "gantry-sim/sim_motion.h"
#include "gantry-sim/sim_optics.h"
#include "gantry-sim/sim_scene.h"

using namespace lithoscan;
using namespace lithoscan::acq;
using namespace lithoscan::sim;
using lithoscan::test::FakeTransport;
using namespace std::chrono_literals;

namespace {

OpticsOptions exact() {
    OpticsOptions o;
    o.noiseSigma = 0;
    o.dropout = 0;
    return o;
}

}  // namespace

TEST(GantrySimOptics, ASphereIsMeasuredOnItsSurfaceWhereLaserAndCameraSeeIt) {
    const CalibrationSphere s{500, 300, 12.5};
    const SimHeads heads = makeSimHeads(0);
    ProfileCaster caster(sphereMesh(s, 64), heads.truth, exact(), -40, 1090);
    const Eigen::Vector3d centre(s.x, s.y, s.radius);
    for (std::int32_t yUm : {300000, 295000, 310000}) {
        const auto line = caster.line(yUm, 250, 2);
        for (int h = 0; h < 4; ++h) {
            const auto& g = heads.truth[h];
            const double glass = h >= 2 ? refractionOffset(exact(), std::acos(std::abs(g.laser.z()))) : 0.0;
            std::size_t n = 0;
            for (std::int64_t k = line->kMin; k < line->kMin + line->rows; ++k) {
                const auto* r = line->profile(h, k);
                for (int i = 0; i < line->points; ++i) {
                    if (r[i] == 0) continue;
                    ++n;
                    const double range = r[i] * kRangeUnit + glass;  // undo the glass's shortening
                    const Eigen::Vector3d p = Eigen::Vector3d(k * 0.25, yUm * 1e-3, 0) + g.origin +
                                              lateralOf(i, line->points, 0.2) * g.lateral + range * g.laser;
                    const Eigen::Vector3d normal = (p - centre).normalized();
                    ASSERT_NEAR((p - centre).norm(), s.radius, 0.02) << "head " << h;
                    // Seen by the laser (it faces the laser) and by the camera; the tolerance is
                    // the facets' deviation from the analytic normal (64 rings: pi/64).
                    EXPECT_LT(normal.dot(g.laser), 0.05);
                    EXPECT_GT(normal.dot(g.camera), -0.05);
                }
            }
            EXPECT_GT(n, 1000u) << "head " << h << " line " << yUm;
        }
    }
}

TEST(GantrySimOptics, HeadsUnderTheGlassSeeTheRefractionOffset) {
    const OpticsOptions o;
    const double d = refractionOffset(o, 30 * 3.14159265358979 / 180);
    EXPECT_NEAR(d, 8.0 * (1 - std::cos(0.5235987756) / std::sqrt(1.52 * 1.52 - 0.25)), 1e-9);
    EXPECT_GT(d, 3.0);
    EXPECT_LT(d, 3.3);
    EXPECT_DOUBLE_EQ(refractionOffset(o, 0.0), 8.0 * (1 - 1 / 1.52));
}

TEST(GantrySimOptics, MeasuringAgainGivesTheSameRanges) {
    const CalibrationSphere s{200, 100, 10};
    const SimHeads heads = makeSimHeads(7);
    OpticsOptions o;  // with noise and dropouts
    ProfileCaster a(sphereMesh(s), heads.truth, o, -40, 1090), b(sphereMesh(s), heads.truth, o, -40, 1090);
    const auto la = a.line(100000, 500, 5), lb = b.line(100000, 500, 5);
    for (int h = 0; h < 4; ++h) EXPECT_EQ(la->ranges[h], lb->ranges[h]);
    EXPECT_EQ(a.line(100000, 500, 5).get(), la.get());  // cached
}

TEST(GantrySimHeads, TheFactoryCalibrationIsSlightlyWrongOnPurpose) {
    const SimHeads s = makeSimHeads(7);
    for (int h = 0; h < 4; ++h) {
        const auto reported = geometryFromCalibration(s.reported[h]);
        const double offset = (reported.origin - s.truth[h].origin).norm();
        const double angle = std::acos(std::min(1.0, reported.laser.dot(s.truth[h].laser)));
        EXPECT_GT(offset + angle, 1e-4) << h;
        EXPECT_LT(offset, 0.3 * std::sqrt(3.0) + 1e-6) << h;
        EXPECT_LT(angle, 0.002 * std::sqrt(3.0) * 2) << h;
    }
    const SimHeads exactHeads = makeSimHeads(0);
    EXPECT_NEAR((geometryFromCalibration(exactHeads.reported[0]).origin - exactHeads.truth[0].origin).norm(), 0, 1e-6);
}

namespace {

// The GRBL client talking to the simulated controller through a fake line; every idle read
// lets 20 ms of simulated time pass.
struct MotionRig {
    FakeTransport line;
    std::unique_ptr<GrblSim> grbl;
    explicit MotionRig(MotionOptions o = {}) {
        grbl = std::make_unique<GrblSim>(o, [this](const std::string& s) { line.push(s); });
        line.device = [this](FakeTransport&, std::string_view s) {
            grbl->receive(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
        };
        line.idle = [this](FakeTransport&) { grbl->advance(0.02); };
    }
};

}  // namespace

TEST(GantrySimMotion, BehavesAsGrbl11ForTheClient) {
    MotionRig rig;
    GrblClient c(rig.line);
    ASSERT_FALSE(c.connect());
    EXPECT_EQ(c.version(), "1.1h");
    EXPECT_EQ(c.lastStatus()->state, GrblState::Alarm);  // homing required at power-on
    const auto locked = c.command("G1 X10 F1000", 1s);
    EXPECT_EQ(locked.error, 9);
    ASSERT_FALSE(c.home(10s));
    // GRBL's machine frame after homing ($23=0: the switches at the maximum end): 0 at the
    // switches, -max_travel at the other end; the pull-off ($27=1) leaves the carriage at -1, -1,
    // the board frame's 1089, 589.
    EXPECT_DOUBLE_EQ(c.lastStatus()->mpos[0], -1.0);
    EXPECT_DOUBLE_EQ(c.lastStatus()->mpos[1], -1.0);
    EXPECT_NEAR(rig.grbl->x(), 1089.0, 1e-9);
    ASSERT_TRUE(c.command("G92 X1089 Y589", 1s).ok);  // the board frame as the work frame
    // Stream many short moves: character counting keeps the 127 usable bytes from overflowing.
    for (int i = 0; i < 60; ++i) c.moveTo(10.0 + i, 20.0 + (i % 3), 6000);
    EXPECT_LE(c.bytesInFlight(), 127u);
    ASSERT_FALSE(c.waitIdle(30s));
    EXPECT_EQ(rig.grbl->rxOverflows(), 0u);
    EXPECT_DOUBLE_EQ(c.lastStatus()->wpos(0), 69.0);
    EXPECT_DOUBLE_EQ(c.lastStatus()->wpos(1), 22.0);
    EXPECT_DOUBLE_EQ(c.lastStatus()->mpos[0], 69.0 - 1090.0);
    EXPECT_NEAR(rig.grbl->x(), 69.0, 1e-9);
}

TEST(GantrySimMotion, SoftLimitsJogCancelAndHardLimits) {
    MotionRig rig;
    GrblClient c(rig.line);
    ASSERT_FALSE(c.connect());
    ASSERT_FALSE(c.home(10s));
    EXPECT_EQ(c.command("$J=G91 X-5000 Y0 F1000", 1s).error, 15);  // jog past the travel
    EXPECT_EQ(c.command("$J=G91 X10 Y0 F1000", 1s).error, 15);     // beyond machine 0, the home end
    const auto jog = c.jog(-500, 0, 600);
    ASSERT_TRUE(c.waitReply(jog, 1s));
    for (int i = 0; i < 20; ++i) c.pump(0ms);
    c.jogCancel();
    ASSERT_FALSE(c.waitIdle(5s));
    EXPECT_GT(c.lastStatus()->mpos[0], -400.0);  // stopped well before the jog's end
    c.moveTo(2000, 0, 1000);                    // soft limit
    const auto f = c.waitIdle(2s);
    EXPECT_EQ(f.kind, GrblFailure::Kind::Alarm);
    EXPECT_NE(f.message.find("travel"), std::string::npos) << f.message;

    MotionOptions o;
    o.alarmAfter = 0.5;
    MotionRig hard(o);
    GrblClient h(hard.line);
    ASSERT_FALSE(h.connect());
    ASSERT_FALSE(h.home(20s));
    h.moveTo(-800, 0, 3000);
    const auto alarm = h.waitIdle(20s);
    EXPECT_EQ(alarm.kind, GrblFailure::Kind::Alarm);
    EXPECT_EQ(h.alarm(), 1);
    EXPECT_EQ(h.command("G1 X1 F100", 300ms).ok, false);  // ignored until a reset
    EXPECT_TRUE(h.criticalAlarm());
}

// GRBL 1.1's critical event: after a soft limit the controller says `[MSG:Reset to continue]`
// and answers nothing, not even `?`, until 0x18; then it answers the aborted line with a stray
// `ok` before its banner and restarts in the alarm lock, which `$X` lifts.
TEST(GantrySimMotion, ASoftLimitIsCriticalUntilAResetAndTheUnlock) {
    MotionRig rig;
    GrblClient c(rig.line);
    std::vector<std::string> pushed;
    c.onPushedLine([&](std::string_view l) { pushed.emplace_back(l); });
    ASSERT_FALSE(c.connect());
    ASSERT_FALSE(c.home(10s));
    const auto beyond = c.moveTo(2000, 0, 1000);
    EXPECT_FALSE(c.waitReply(beyond, 300ms));  // no answer: GRBL waits for the reset
    EXPECT_EQ(c.alarm(), 2);
    EXPECT_TRUE(c.criticalAlarm());
    EXPECT_NE(std::find(pushed.begin(), pushed.end(), "[MSG:Reset to continue]"), pushed.end());
    EXPECT_FALSE(c.queryStatus(300ms));          // '?' goes unanswered
    EXPECT_FALSE(c.command("$X", 300ms).ok);     // and so does every line
    pushed.clear();
    const auto f = c.resetAfterAlarm(2s);
    ASSERT_FALSE(f) << f.message;
    ASSERT_GE(pushed.size(), 2u);
    EXPECT_EQ(pushed.front(), "ok");             // the aborted line's answer, before the banner, ignored
    EXPECT_NE(std::find(pushed.begin(), pushed.end(), "[MSG:'$H'|'$X' to unlock]"), pushed.end());
    EXPECT_FALSE(c.criticalAlarm());
    const auto st = c.queryStatus(1s);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->state, GrblState::Idle);       // unlocked by the $X
    EXPECT_DOUBLE_EQ(st->mpos[0], -1.0);         // a soft limit keeps the position (the pull-off's)
    EXPECT_TRUE(c.command("G1 X-10 F3000", 1s).ok);
    ASSERT_FALSE(c.waitIdle(10s));
    EXPECT_DOUBLE_EQ(c.lastStatus()->mpos[0], -10.0);
}

namespace {

// The sensor client talking to the simulated hub through a fake line.
struct HubRig {
    ProfileCaster caster;
    std::unique_ptr<HubSim> hub;
    FakeTransport line;
    double now = 0;
    HubRig(FaultOptions faults)
        : caster(sphereMesh({100, 50, 12.5}), makeSimHeads(3).truth, OpticsOptions{}, -40, 1090) {
        const auto heads = makeSimHeads(3);
        hub = std::make_unique<HubSim>(caster, std::vector<HeadCalibration>(heads.reported.begin(), heads.reported.end()), faults,
                                       [this](const std::vector<std::uint8_t>& w) {
                                           line.push(std::string_view(reinterpret_cast<const char*>(w.data()), w.size()));
                                       },
                                       nullptr);
        line.device = [this](FakeTransport&, std::string_view s) {
            hub->receive(reinterpret_cast<const std::uint8_t*>(s.data()), s.size(), now);
        };
        line.idle = [this](FakeTransport&) {
            now += 0.005;
            hub->tick(now);
        };
    }
};

}  // namespace

TEST(GantrySimHub, EveryProfileArrivesOnceThroughDropsDuplicatesAndCorruption) {
    FaultOptions faults;
    faults.drop = 0.05;
    faults.duplicate = 0.05;
    faults.corrupt = 1e-3;
    HubRig rig(faults);
    SensorClient c(rig.line);
    ASSERT_FALSE(c.connect()) << c.failure().message;
    EXPECT_EQ(c.hello().deviceId, "LSHUB-SIM-0001");
    ConfigMessage cfg;
    cfg.pitchUm = 500;
    cfg.lateralStep = 5;
    ASSERT_FALSE(c.configure(cfg));
    std::map<std::uint32_t, int> got;
    std::map<std::tuple<int, int, int>, int> places;
    c.onProfile([&](std::uint32_t s, const ProfileMessage& p) {
        ++got[s];
        ++places[{p.head, p.encoderXUm, p.encoderYUm}];
    });
    ASSERT_FALSE(c.start());
    const std::uint32_t first = c.lastMark();
    // The carriage crosses x = 50 .. 150 at y = 50 in 1 mm segments.
    for (double x = 50; x < 150; x += 1) {
        rig.hub->onSegment(MotionSegment{x, 50, x + 1, 50, x});
        c.pump(0ms);
    }
    ASSERT_FALSE(c.stop());
    const std::uint32_t end = c.lastMark();
    EXPECT_EQ(end - first, 200u * 4u);  // a trigger every 0.5 mm, four heads
    // RESEND runs on the client's clock (50 ms, then every 300 ms): give it real time.
    for (int i = 0; i < 600 && !c.settled(end); ++i) {
        c.pump(1ms);
        std::this_thread::sleep_for(5ms);
    }
    EXPECT_TRUE(c.settled(end));
    EXPECT_TRUE(c.takeLost().empty());
    EXPECT_EQ(got.size(), end - first);
    for (const auto& [s, n] : got) EXPECT_EQ(n, 1) << s;
    EXPECT_EQ(places.size(), end - first);
    EXPECT_GT(c.stats().recovered, 0u);
    EXPECT_GT(c.stats().duplicates, 0u);
}

TEST(GantrySimHub, RequestsOutOfOrderAreRefusedInWords) {
    HubRig rig(FaultOptions{});
    SensorClient c(rig.line);
    ASSERT_FALSE(c.connect());
    const auto f = c.start();  // START before CONFIG
    EXPECT_EQ(f.kind, SensorFailure::Kind::Refused);
    EXPECT_NE(f.message.find("CONFIG before START"), std::string::npos) << f.message;
}

TEST(GantrySimHub, VersionNegotiationRefusesHostsItCannotServe) {
    HubRig rig(FaultOptions{});
    std::vector<DecodeResult> out;
    FrameDecoder d;
    rig.line.device = nullptr;
    auto exchange = [&](const Frame& f) {
        const auto wire = encodeFrame(f);
        rig.hub->receive(wire.data(), wire.size(), 0);
        std::uint8_t buf[4096];
        out.clear();
        for (;;) {
            const auto r = rig.line.read(buf, 0ms);
            if (!r.ok()) break;
            d.feed(std::span(buf, r.bytes), [&](DecodeResult&& x) { out.push_back(std::move(x)); });
        }
    };
    // A host that speaks only versions 2..3.
    exchange(Frame{1, static_cast<std::uint8_t>(MessageType::Hello), 5, HelloRequest{2, 3}.encode()});
    ASSERT_EQ(out.size(), 1u);
    const Frame& e = std::get<Frame>(out[0]);
    ASSERT_TRUE(e.is(MessageType::Error));
    EXPECT_EQ(e.sequence, 5u);
    const auto m = std::get<ErrorMessage>(ErrorMessage::decode(e.payload));
    EXPECT_EQ(m.code, ErrorCode::UnsupportedVersion);
    EXPECT_EQ(m.detail, (1u << 8) | 1u);
    // A host speaking 1..4 gets version 1.
    exchange(Frame{1, static_cast<std::uint8_t>(MessageType::Hello), 6, HelloRequest{1, 4}.encode()});
    ASSERT_GE(out.size(), 1u);
    const Frame& h = std::get<Frame>(out[0]);
    ASSERT_TRUE(h.is(MessageType::Hello, true));
    EXPECT_EQ(std::get<HelloReply>(HelloReply::decode(h.payload)).version, 1);
    // A packet of an unknown version is answered in version 1.
    exchange(Frame{7, static_cast<std::uint8_t>(MessageType::Heartbeat), 7, {}});
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(std::get<ErrorMessage>(ErrorMessage::decode(std::get<Frame>(out[0]).payload)).code, ErrorCode::UnsupportedVersion);
}

TEST(GantrySimHeads, TheTruthFileGivesTheCalibrationStageItsAnswer) {
    test::ScratchDir dir;
    const SimHeads heads = makeSimHeads(7);
    const OpticsOptions o;
    TruthInfo t{&heads, o.glassThickness, o.refractiveIndex, o.noiseSigma, o.dropout, {0, 0, 3.17, 3.17}, CalibrationSphere{300, 200, 12.5}, {}};
    writeTruth(dir / "truth.json", t);
    std::ifstream f(dir / "truth.json");
    const auto j = nlohmann::json::parse(f);
    EXPECT_EQ(j["format"], "lithoscan-gantry-truth");
    ASSERT_EQ(j["heads"].size(), 4u);
    for (int h = 0; h < 4; ++h) {
        const auto& head = j["heads"][h];
        EXPECT_EQ(head["head"], std::string(1, "ABCD"[h]));
        const auto origin = head["true"]["origin"].get<std::vector<double>>();
        for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(origin[i], heads.truth[h].origin[i]);
        EXPECT_FLOAT_EQ(head["reported"]["offset"][0].get<float>(), heads.reported[h].offset[0]);
    }
    EXPECT_DOUBLE_EQ(j["calibration_sphere"]["radius"].get<double>(), 12.5);
    EXPECT_DOUBLE_EQ(j["glass"]["refractive_index"].get<double>(), 1.52);
}

// GRBL 1.1's limits on what it reads: 79 characters a line (error:11 beyond, the line dropped),
// and a client that never sends such a line.
TEST(GantrySimMotion, LinesBeyondEightyCharactersAreRefusedAndNeverSent) {
    MotionRig rig;
    GrblClient c(rig.line);
    ASSERT_FALSE(c.connect());
    ASSERT_FALSE(c.home(10s));
    rig.line.written.clear();
    const std::string longLine = "G1 X10." + std::string(80, '0') + " F3000";  // 94 characters
    EXPECT_THROW(c.send(longLine), lithoscan::InvalidArgument);
    EXPECT_TRUE(rig.line.written.empty());
    // A host that sends it anyway, as the client did with its 127-character limit:
    const std::string sent = longLine + "\n";
    rig.grbl->receive(reinterpret_cast<const std::uint8_t*>(sent.data()), sent.size());
    rig.grbl->advance(0.02);
    std::uint8_t buf[256];
    const auto r = rig.line.read(buf, 0ms);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(buf), r.bytes), "error:11\r\n");
    EXPECT_NEAR(rig.grbl->x(), 1089.0, 1e-9);  // not executed (the carriage where homing left it)
    // 79 characters and the newline are read and executed.
    EXPECT_TRUE(c.command("G1X-10." + std::string(67, '0') + "F3000", 1s).ok);
    ASSERT_FALSE(c.waitIdle(10s));
    EXPECT_NEAR(rig.grbl->x(), 1080.0, 1e-9);
}

// '?' only raises a flag in GRBL: requests that come together get one report, and none comes
// during homing; the client waits for rest by position and state, not by counting reports.
TEST(GantrySimMotion, StatusRequestsMergeAndHomingAnswersNone) {
    MotionRig rig;
    GrblClient c(rig.line);
    ASSERT_FALSE(c.connect());
    ASSERT_FALSE(c.home(10s));
    const auto before = c.statusReportsReceived();
    for (int i = 0; i < 10; ++i) c.requestStatus();
    for (int i = 0; i < 5; ++i) c.pump(0ms);
    EXPECT_EQ(c.statusReportsReceived(), before + 1);
    EXPECT_EQ(rig.grbl->statusRequests() - rig.grbl->statusReports(), 9u);
    c.moveTo(-300, -200, 6000);
    ASSERT_FALSE(c.waitIdle(20s));
    EXPECT_DOUBLE_EQ(c.lastStatus()->mpos[0], -300.0);
    // Homing from there takes simulated seconds; '?' meanwhile goes unanswered.
    const auto home = c.send("$H");
    const auto during = c.statusReportsReceived();
    for (int i = 0; i < 32 && !c.waitReply(home, 0ms); ++i) {
        c.requestStatus();
        c.pump(0ms);
        if (!c.waitReply(home, 0ms)) {
            EXPECT_EQ(c.statusReportsReceived(), during);
        }
    }
    ASSERT_TRUE(c.waitReply(home, 20s));
    ASSERT_FALSE(c.waitIdle(5s));
    EXPECT_DOUBLE_EQ(c.lastStatus()->mpos[0], -1.0);  // the pull-off
}

// GRBL's homing ends $27 away from the switches (limits_go_home's pull-off): machine -$27 with
// the switches at the maximum end, $27 - max_travel at the minimum end ($23 bits set).
TEST(GantrySimMotion, HomingBacksOffTheSwitchesByThePullOff) {
    MotionOptions o;
    o.pullOff = 5;
    MotionRig toMax(o);
    GrblClient a(toMax.line);
    ASSERT_FALSE(a.connect());
    ASSERT_FALSE(a.home(10s));
    EXPECT_DOUBLE_EQ(a.lastStatus()->mpos[0], -5.0);
    EXPECT_DOUBLE_EQ(a.lastStatus()->mpos[1], -5.0);
    EXPECT_NEAR(toMax.grbl->x(), 1085.0, 1e-9);
    EXPECT_EQ(a.readSettings(1s)->at(27), "5.000");

    o.homingDirMask = 3;
    MotionRig toMin(o);
    GrblClient b(toMin.line);
    ASSERT_FALSE(b.connect());
    ASSERT_FALSE(b.home(10s));
    EXPECT_DOUBLE_EQ(b.lastStatus()->mpos[0], 5.0 - 1130.0);
    EXPECT_DOUBLE_EQ(b.lastStatus()->mpos[1], 5.0 - 630.0);
    EXPECT_NEAR(toMin.grbl->x(), -35.0, 1e-9);  // the switch at the board frame's -40, 5 mm off it
    // The same machine frame either way: machine 0 is the board frame's maximum end (G54 is 0).
    ASSERT_TRUE(b.command("G1 X-10 Y-10 F6000", 1s).ok);
    ASSERT_FALSE(b.waitIdle(20s));
    EXPECT_NEAR(toMin.grbl->x(), 1080.0, 1e-9);
}

// G54..G59 with G10 L2 Pn (P0: the active one), kept across a reset that selects G54 again;
// `$#` lists all six; WCO is the active system plus G92. A startup block (another program's
// `$N0=G55`) selects G55 again after every reset that does not end in the alarm lock and after
// homing, echoed ">G55:ok".
TEST(GantrySimMotion, WorkSystemsG54ToG59AndTheirStartupBlock) {
    MotionOptions o;
    o.coordSystems[2] = std::array<double, 2>{-700, -100};  // G56 left by another program
    o.startupBlocks = {"G55"};
    MotionRig rig(o);
    GrblClient c(rig.line);
    std::vector<std::string> pushed;
    c.onPushedLine([&](std::string_view l) { pushed.emplace_back(l); });
    ASSERT_FALSE(c.connect());  // in the homing lock: no startup block yet
    EXPECT_EQ(std::find(pushed.begin(), pushed.end(), ">G55:ok"), pushed.end());
    ASSERT_FALSE(c.home(10s));
    EXPECT_NE(std::find(pushed.begin(), pushed.end(), ">G55:ok"), pushed.end());  // after homing
    ASSERT_TRUE(c.command("G10 L2 P2 X-300 Y-150", 1s).ok);
    EXPECT_EQ(c.command("G10 L2 P7 X0 Y0", 1s).error, 29);
    EXPECT_EQ(c.command("G10 L2 X0 Y0", 1s).error, 28);
    auto st = c.queryStatus(1s);
    ASSERT_TRUE(st && st->wcoInReport);
    EXPECT_DOUBLE_EQ(st->wco[0], -300.0);  // G55 is active
    EXPECT_DOUBLE_EQ(st->wco[1], -150.0);
    ASSERT_TRUE(c.command("G56", 1s).ok);
    st = c.queryStatus(1s);
    ASSERT_TRUE(st && st->wcoInReport);
    EXPECT_DOUBLE_EQ(st->wco[0], -700.0);
    ASSERT_TRUE(c.command("G10 L2 P0 X-710", 1s).ok);  // P0: the active system, G56
    ASSERT_TRUE(c.command("G92 X0 Y0", 1s).ok);       // on top of it: the work position is 0 here
    st = c.queryStatus(1s);
    ASSERT_TRUE(st && st->wcoInReport);
    EXPECT_NEAR(st->wpos(0), 0.0, 1e-9);
    EXPECT_NEAR(st->wco[0], -1.0, 1e-9);  // WCO = G56 + G92 = the machine position
    const auto offsets = c.readOffsets(1s);
    ASSERT_TRUE(offsets);
    EXPECT_EQ(offsets->at("G54"), "0.000,0.000,0.000");
    EXPECT_EQ(offsets->at("G55"), "-300.000,-150.000,0.000");
    EXPECT_EQ(offsets->at("G56"), "-710.000,-100.000,0.000");
    EXPECT_EQ(offsets->at("G59"), "0.000,0.000,0.000");
    EXPECT_EQ(offsets->at("G92"), "709.000,99.000,0.000");
    // A reset: G92 cleared, G54 selected, then the startup block's G55; the offsets stay.
    pushed.clear();
    ASSERT_FALSE(c.connect());
    EXPECT_NE(std::find(pushed.begin(), pushed.end(), ">G55:ok"), pushed.end());
    st = c.lastStatus();  // connect()'s report, the first after the reset: it carries WCO
    ASSERT_TRUE(st && st->wcoInReport);
    EXPECT_DOUBLE_EQ(st->wco[0], -300.0);
    EXPECT_EQ(c.readOffsets(1s)->at("G56"), "-710.000,-100.000,0.000");
}

// $10=0: reports carry WPos, not MPos (bit 1 adds Bf:); the client adds the WCO it last saw
// back, so its machine position and rest detection are the same as with MPos.
TEST(GantrySimMotion, WorkPositionReportsAreReadWithTheirOffset) {
    MotionOptions o;
    o.statusMask = 0;
    o.g54X = -500;
    o.g54Y = -200;
    MotionRig rig(o);
    GrblClient c(rig.line);
    ASSERT_FALSE(c.connect());
    ASSERT_FALSE(c.home(10s));
    EXPECT_EQ(c.readSettings(1s)->at(10), "0");
    c.moveTo(100, 50, 6000);  // work frame: G54
    ASSERT_FALSE(c.waitIdle(20s));
    const auto st = c.queryStatus(1s);
    ASSERT_TRUE(st);
    EXPECT_NE(st->raw.find("|WPos:100.000,50.000,"), std::string::npos) << st->raw;
    EXPECT_EQ(st->raw.find("MPos"), std::string::npos) << st->raw;
    EXPECT_EQ(st->raw.find("Bf:"), std::string::npos) << st->raw;
    EXPECT_DOUBLE_EQ(st->mpos[0], -400.0);
    EXPECT_NEAR(rig.grbl->x(), 1090.0 - 400.0, 1e-9);
    ASSERT_TRUE(c.command("$10=3", 1s).ok);  // MPos and the buffer state
    const auto both = c.queryStatus(1s);
    ASSERT_TRUE(both);
    EXPECT_NE(both->raw.find("|MPos:-400.000,-150.000,"), std::string::npos) << both->raw;
    EXPECT_GE(both->plannerFree, 0);
}

// A hard limit hit before the controller was switched off: at power-on the X switch is still
// pressed. GRBL (CHECK_LIMITS_AT_INIT) says [MSG:Check Limits] after every reset and stays in
// the alarm lock, reports Pn:X; `$X` unlocks, but moving off the switch changes its pin, which
// GRBL takes for a hard limit (ALARM:1, critical). Homing starts from the switch and backs off it.
TEST(GantrySimMotion, APressedLimitSwitchAlarmsOnAnyMoveButHoming) {
    MotionOptions o;
    o.limitPressed = true;
    MotionRig rig(o);
    GrblClient c(rig.line);
    std::vector<std::string> pushed;
    c.onPushedLine([&](std::string_view l) { pushed.emplace_back(l); });
    ASSERT_FALSE(c.connect());
    EXPECT_NE(std::find(pushed.begin(), pushed.end(), "[MSG:Check Limits]"), pushed.end());
    ASSERT_TRUE(c.lastStatus());
    EXPECT_EQ(c.lastStatus()->state, GrblState::Alarm);
    EXPECT_EQ(c.lastStatus()->pins, "X");
    ASSERT_FALSE(c.unlock());
    c.moveTo(-20, 0, 3000);
    const auto f = c.waitIdle(5s);
    EXPECT_EQ(f.kind, GrblFailure::Kind::Alarm);
    EXPECT_EQ(c.alarm(), 1);
    EXPECT_TRUE(c.criticalAlarm());
    ASSERT_FALSE(c.resetAfterAlarm(2s));
    // Released now (the carriage moved off it before stopping): homing finds the switch again.
    MotionRig fresh(o);
    GrblClient h(fresh.line);
    ASSERT_FALSE(h.connect());
    ASSERT_FALSE(h.home(10s));
    const auto st = h.queryStatus(1s);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->state, GrblState::Idle);
    EXPECT_TRUE(st->pins.empty()) << st->raw;
    EXPECT_DOUBLE_EQ(st->mpos[0], -1.0);
    h.moveTo(-300, -100, 6000);
    ASSERT_FALSE(h.waitIdle(20s));  // no alarm: the pull-off released the switch
    EXPECT_FALSE(h.alarm());
}
