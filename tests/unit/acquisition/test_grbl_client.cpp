// The GRBL 1.1 motion client (acquisition/grbl_client.h) against a scripted controller:
// banner and reset, character counting against the 127 usable bytes, ok/error/ALARM, pushed
// lines, status reports, and a hang-up, all as values a curator can read.
#include <gtest/gtest.h>

#include "acquisition/grbl_client.h"
#include "base/error.h"
#include "fake_transport.h"

using namespace lithoscan::acq;
using lithoscan::test::FakeTransport;
using namespace std::chrono_literals;

namespace {

GrblOptions quick() {
    GrblOptions o;
    o.bannerTimeout = 200ms;
    o.statusTimeout = 200ms;
    return o;
}

// A controller that answers a reset with the banner and '?' with a status report.
void grblLike(FakeTransport& t, std::string_view s, const char* state = "Idle") {
    for (char c : s) {
        if (c == '\x18') t.push("\r\nGrbl 1.1h ['$' for help]\r\n[MSG:'$H'|'$X' to unlock]\r\n");
        if (c == '?') t.push(std::string("<") + state + "|MPos:0.000,0.000,0.000|FS:0,0>\r\n");
    }
}

std::size_t count(const std::string& s, std::string_view what) {
    std::size_t n = 0;
    for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
}

}  // namespace

TEST(GrblClient, ConnectResetsReadsTheBannerAndPushedMessages) {
    FakeTransport t;
    t.device = [](FakeTransport& f, std::string_view s) { grblLike(f, s, "Alarm"); };
    GrblClient c(t, quick());
    std::vector<std::string> pushed;
    c.onPushedLine([&](std::string_view l) { pushed.emplace_back(l); });
    const auto f = c.connect();
    ASSERT_FALSE(f) << f.message;
    EXPECT_EQ(c.version(), "1.1h");
    EXPECT_EQ(t.written.front(), '\x18');
    ASSERT_TRUE(c.lastStatus());
    EXPECT_EQ(c.lastStatus()->state, GrblState::Alarm);
    EXPECT_NE(std::find(pushed.begin(), pushed.end(), "[MSG:'$H'|'$X' to unlock]"), pushed.end());
}

TEST(GrblClient, AWrongDeviceOrSilenceIsNotGrbl) {
    FakeTransport marlin;
    marlin.device = [](FakeTransport& f, std::string_view) { f.push("start\nMarlin 2.1.2\n"); };
    GrblClient a(marlin, quick());
    auto f = a.connect();
    EXPECT_EQ(f.kind, GrblFailure::Kind::NotGrbl);
    EXPECT_NE(f.message.find("start"), std::string::npos) << f.message;

    FakeTransport silent;
    GrblClient b(silent, quick());
    f = b.connect();
    EXPECT_EQ(f.kind, GrblFailure::Kind::NotGrbl);
    EXPECT_NE(f.message.find("no banner"), std::string::npos) << f.message;

    FakeTransport old;
    old.device = [](FakeTransport& t, std::string_view s) {
        if (s.find('\x18') != std::string_view::npos) t.push("Grbl 0.9j ['$' for help]\r\n");
    };
    GrblClient o(old, quick());
    f = o.connect();
    EXPECT_EQ(f.kind, GrblFailure::Kind::NotGrbl);
    EXPECT_NE(f.message.find("0.9j"), std::string::npos);
}

TEST(GrblClient, StreamsByCharacterCountingAgainstThe127UsableBytes) {
    FakeTransport t;  // answers nothing until told
    GrblClient c(t);
    const std::string line = "G1 X100.000 Y20.000";  // 19 characters + newline = 20
    std::vector<std::uint64_t> ids;
    for (int i = 0; i < 10; ++i) ids.push_back(c.send(line));
    EXPECT_EQ(count(t.written, "\n"), 6u);  // 6 * 20 = 120 <= 127 < 7 * 20
    EXPECT_EQ(c.bytesInFlight(), 120u);
    EXPECT_EQ(c.linesQueued(), 4u);
    t.push("ok\r\n");
    c.pump(0ms);
    EXPECT_EQ(count(t.written, "\n"), 7u);
    EXPECT_EQ(c.bytesInFlight(), 120u);
    t.push("ok\r\nerror:22\r\nok\r\n");
    c.pump(0ms);
    EXPECT_EQ(count(t.written, "\n"), 10u);
    ASSERT_TRUE(c.waitReply(ids[0], 0ms));
    EXPECT_TRUE(c.waitReply(ids[0], 0ms)->ok);
    const auto bad = c.waitReply(ids[2], 0ms);
    ASSERT_TRUE(bad);
    EXPECT_FALSE(bad->ok);
    EXPECT_EQ(bad->error, 22);
    EXPECT_NE(bad->message.find("feed rate"), std::string::npos);
    EXPECT_FALSE(c.waitReply(ids[9], 0ms));  // not answered yet
    EXPECT_THROW(c.send(std::string(130, 'G')), lithoscan::InvalidArgument);
    EXPECT_THROW(c.send("G1\nG1"), lithoscan::InvalidArgument);
}

TEST(GrblClient, PushedLinesDoNotConsumeAnswers) {
    FakeTransport t;
    GrblClient c(t);
    std::vector<std::string> pushed;
    c.onPushedLine([&](std::string_view l) { pushed.emplace_back(l); });
    const auto id = c.send("$G");
    t.push("[GC:G0 G54 G17 G21 G90 G94 M5 M9 T0 F0 S0]\r\n[MSG:Pgm End]\r\nok\r\n");
    const auto r = c.waitReply(id, 100ms);
    ASSERT_TRUE(r);
    EXPECT_TRUE(r->ok);
    EXPECT_EQ(pushed.size(), 2u);
    EXPECT_EQ(c.bytesInFlight(), 0u);
}

TEST(GrblClient, AnAlarmDuringAMoveIsReportedInWords) {
    FakeTransport t;
    GrblClient c(t);
    c.moveTo(500, 200, 3000);
    EXPECT_NE(t.written.find("G90 G1 X500.000 Y200.000 F3000.000\n"), std::string::npos);
    t.push("ok\r\nALARM:1\r\n[MSG:Reset to continue]\r\n");
    const auto f = c.waitIdle(200ms);
    EXPECT_EQ(f.kind, GrblFailure::Kind::Alarm);
    EXPECT_NE(f.message.find("limit switch"), std::string::npos) << f.message;
    EXPECT_EQ(c.alarm(), 1);
}

TEST(GrblClient, SoftResetAnswersEveryLineInFlight) {
    FakeTransport t;
    GrblClient c(t);
    const auto a = c.send("G1 X1 F100");
    const auto b = c.send("G1 X2 F100");
    c.softReset();
    EXPECT_EQ(t.written.back(), '\x18');
    EXPECT_EQ(c.bytesInFlight(), 0u);
    for (auto id : {a, b}) {
        const auto r = c.waitReply(id, 0ms);
        ASSERT_TRUE(r);
        EXPECT_FALSE(r->ok);
        EXPECT_NE(r->message.find("reset"), std::string::npos);
    }
    // An `ok` arriving after the reset belongs to nothing and is not miscounted.
    t.push("ok\r\nGrbl 1.1h ['$' for help]\r\n");
    c.pump(0ms);
    EXPECT_EQ(c.bytesInFlight(), 0u);
}

TEST(GrblClient, RealTimeCommandsAreSingleBytesOutsideTheCount) {
    FakeTransport t;
    GrblClient c(t);
    c.send("$J=G91 X10.000 Y0.000 F1000.000");
    const auto inFlight = c.bytesInFlight();
    c.feedHold();
    c.cycleStart();
    c.jogCancel();
    c.requestStatus();
    EXPECT_EQ(c.bytesInFlight(), inFlight);
    EXPECT_EQ(t.written.substr(t.written.size() - 4), "!~\x85?");
}

TEST(GrblClient, HomingWaitsForItsOkAndThenIdle) {
    FakeTransport t;
    t.device = [](FakeTransport& f, std::string_view s) {
        if (s == "$H\n") f.push("ok\r\n");
        grblLike(f, s);
    };
    GrblClient c(t, quick());
    EXPECT_FALSE(c.home(500ms));
    FakeTransport failing;
    failing.device = [](FakeTransport& f, std::string_view s) {
        if (s == "$H\n") f.push("ALARM:9\r\nok\r\n");
    };
    GrblClient d(failing, quick());
    const auto f = d.home(500ms);
    EXPECT_EQ(f.kind, GrblFailure::Kind::Alarm);
    EXPECT_NE(f.message.find("limit switch was not found"), std::string::npos) << f.message;
}

TEST(GrblClient, StatusReportsParse) {
    auto s = parseGrblStatus("<Run|MPos:10.500,-2.000,0.000|Bf:15,128|FS:3000,0|Pn:X>");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->state, GrblState::Run);
    EXPECT_DOUBLE_EQ(s->mpos[0], 10.5);
    EXPECT_DOUBLE_EQ(s->mpos[1], -2.0);
    EXPECT_EQ(s->plannerFree, 15);
    EXPECT_EQ(s->rxFree, 128);
    EXPECT_DOUBLE_EQ(s->feed, 3000);
    EXPECT_EQ(s->pins, "X");
    s = parseGrblStatus("<Hold:1|WPos:1.000,2.000,3.000|WCO:10.000,20.000,30.000>");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->state, GrblState::Hold);
    EXPECT_EQ(s->subState, 1);
    EXPECT_DOUBLE_EQ(s->mpos[0], 11.0);
    EXPECT_DOUBLE_EQ(s->mpos[2], 33.0);
    const double wco[3] = {5, 5, 5};
    s = parseGrblStatus("<Idle|WPos:1.000,2.000,3.000|F:0>", wco);
    ASSERT_TRUE(s);
    EXPECT_DOUBLE_EQ(s->mpos[1], 7.0);
    EXPECT_FALSE(parseGrblStatus("<Bogus|MPos:0,0,0>"));
    EXPECT_FALSE(parseGrblStatus("<Idle|FS:0,0>"));
    EXPECT_FALSE(parseGrblStatus("ok"));
}

TEST(GrblClient, AHangUpFailsWaitsInsteadOfBlocking) {
    FakeTransport t;
    GrblClient c(t);
    const auto id = c.send("G1 X1 F100");
    t.hungUp = true;
    const auto r = c.waitReply(id, 5s);
    ASSERT_TRUE(r);
    EXPECT_FALSE(r->ok);
    EXPECT_EQ(c.failure().kind, GrblFailure::Kind::Disconnected);
    EXPECT_NE(c.failure().message.find("hung up"), std::string::npos);
}

TEST(GrblClient, CodesReadAsSentences) {
    EXPECT_NE(grblErrorText(9).find("alarm"), std::string::npos);
    EXPECT_NE(grblErrorText(9).find("GRBL error 9"), std::string::npos);
    EXPECT_NE(grblErrorText(99).find("99"), std::string::npos);
    EXPECT_NE(grblAlarmText(2).find("travel"), std::string::npos);
    EXPECT_NE(grblAlarmText(42).find("42"), std::string::npos);
}

// After our reset GRBL may answer the line the reset aborted before its banner: that `ok` must
// not be taken as the answer to the next line.
TEST(GrblClient, TheStrayOkAfterAResetIsIgnored) {
    FakeTransport t;
    bool holdLines = false;
    t.device = [&](FakeTransport& f, std::string_view s) {
        for (char c : s) {
            if (c == '\x18') f.push("ok\r\n\r\nGrbl 1.1h ['$' for help]\r\n");
            if (c == '?') f.push("<Idle|MPos:0.000,0.000,0.000|FS:0,0>\r\n");
        }
        if (s.find("G1") != std::string::npos && holdLines) return;  // in flight, unanswered
        if (s.back() == '\n') f.push("ok\r\n");
    };
    GrblClient c(t, quick());
    ASSERT_FALSE(c.connect());
    holdLines = true;
    const auto a = c.send("G1 X1 F100");
    c.softReset();
    EXPECT_FALSE(c.waitReply(a, 50ms)->ok);  // answered by the reset, not by the stray ok
    const auto b = c.send("G4 P0");          // waits for the banner before it goes out
    EXPECT_EQ(count(t.written, "G4"), 0u);
    ASSERT_TRUE(c.waitReply(b, 500ms));
    EXPECT_TRUE(c.waitReply(b, 0ms)->ok);
    EXPECT_EQ(count(t.written, "G4"), 1u);
}

TEST(GrblClient, LinesAreAtMostEightyBytesAndTheBufferIs127) {
    FakeTransport t;
    GrblClient c(t);
    EXPECT_THROW(c.send(std::string(80, 'G')), lithoscan::InvalidArgument);
    EXPECT_NO_THROW(c.send(std::string(79, 'G')));
    EXPECT_EQ(GrblOptions{}.rxBufferSize, 127u);
}

TEST(GrblClient, JunkFromAWrongDeviceIsShownEscaped) {
    FakeTransport t;
    t.device = [](FakeTransport& f, std::string_view) { f.push(std::string("\x1b[2J\x07 hi\xff\n")); };
    GrblClient c(t, quick());
    const auto f = c.connect();
    EXPECT_EQ(f.kind, GrblFailure::Kind::NotGrbl);
    EXPECT_NE(f.message.find("\\x1b[2J\\x07 hi\\xff"), std::string::npos) << f.message;
    EXPECT_EQ(f.message.find('\x1b'), std::string::npos);
}

// $13=1: GRBL reports positions and offsets in inches; the client reads them in millimetres.
TEST(GrblClient, ReportsInInchesAreReadInMillimetres) {
    const auto s = parseGrblStatus("<Idle|MPos:1.000,-2.000,0.000|FS:0,0|WCO:0.500,0.000,0.000>", nullptr, 25.4);
    ASSERT_TRUE(s);
    EXPECT_DOUBLE_EQ(s->mpos[0], 25.4);
    EXPECT_DOUBLE_EQ(s->mpos[1], -50.8);
    EXPECT_TRUE(s->wcoInReport);
    EXPECT_DOUBLE_EQ(s->wpos(0), 12.7);
    // WPos only, with the last WCO (already in mm).
    const double wco[3] = {12.7, 0, 0};
    const auto w = parseGrblStatus("<Run|WPos:1.000,0.000,0.000|FS:100,0>", wco, 25.4);
    ASSERT_TRUE(w);
    EXPECT_FALSE(w->wcoInReport);
    EXPECT_DOUBLE_EQ(w->mpos[0], 38.1);
}
