// Issue 16 end to end: scans on GRBL 1.1 controllers as a lab meets them, against
// lithoscan-gantry-sim behaving as GRBL does: status requests merged (several `?`, one report;
// none during homing), another program's work systems (G55 active through a startup block,
// G10 L2 offsets on G54..G59), reports in work coordinates ($10=0), and a limit switch left
// pressed by a hard limit. Each scan must end with the same points as on a plain controller,
// in the session's own work frame, checked from WCO; what cannot work is refused in words
// before anything moves.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include "acquisition/journal.h"
#include "acquisition/scan_session.h"
#include "acquisition/transport.h"
#include "e2e/gantry_fixtures.h"
#include "test_support.h"

using namespace lithoscan;
using namespace lithoscan::test;

namespace {

const std::string kFrameChecked = "work frame: the board's corner is at machine position -1090.000, -590.000 (WCO checked)";

// Sends one line to the controller on `port` and returns what it answered up to its `ok`.
std::string ask(const std::string& port, const std::string& line) {
    auto opened = acq::openTransport(port);
    if (!std::holds_alternative<std::unique_ptr<acq::Transport>>(opened)) return "cannot open " + port;
    auto& link = *std::get<std::unique_ptr<acq::Transport>>(opened);
    if (!link.write(line + "\n", std::chrono::milliseconds(500)).ok()) return "cannot write";
    std::string answer;
    std::uint8_t buf[512];
    for (int i = 0; i < 60 && answer.find("ok\r\n") == std::string::npos; ++i) {
        const auto r = link.read(buf, std::chrono::milliseconds(50));
        if (r.ok()) answer.append(reinterpret_cast<const char*>(buf), r.bytes);
    }
    return answer;
}

nlohmann::json journalHeader(const std::filesystem::path& session) {
    const auto journal = acq::readJournal(session / "journal.lsj");
    if (journal.entries.empty()) return {};
    const auto& h = journal.entries.front().payload;
    return nlohmann::json::parse(std::string(h.begin(), h.end()));
}

// "motion: client left: N status requests, M reports" (the simulator, when the scan closed its port).
std::pair<long, long> statusCounts(const std::string& log) {
    const auto at = log.rfind("client left: ");
    long requests = -1, reports = -1;
    if (at != std::string::npos) std::sscanf(log.c_str() + at, "client left: %ld status requests, %ld reports", &requests, &reports);
    return {requests, reports};
}

}  // namespace

// GRBL answers every `?` that came before its next report with that one report, and none during
// homing. A controller that reports at most every 400 ms (a busy main loop) answers a fraction
// of the client's 10 Hz polling: the scan neither breaks nor hangs (a client that waited for an
// answer per `?` would), and its points are those of a plain controller.
TEST(GantryGrbl, MergedStatusReportsNeitherBreakNorStallAScan) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    const CleanScan clean = cleanScan(scene, dir);
    ASSERT_TRUE(clean.ok) << clean.message;
    const double cleanSeconds = clean.seconds;
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "40", "--report-interval", "400"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    const auto session = dir / "merged";
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = scanWithin(180, sim, session, scene.region, dir);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err << sim.log();
    EXPECT_NE(r.out.find(kFrameChecked), std::string::npos) << r.out;
    EXPECT_TRUE(acq::summariseJournal(session).complete);
    EXPECT_EQ(slurp(session / "points.ply"), slurp(dir / "clean" / "points.ply"));
    // The controller really merged: far fewer reports than requests, and homing answered none.
    ASSERT_TRUE(sim.waitForLog("client left:", 10)) << sim.log();
    const auto [requests, reports] = statusCounts(sim.log());
    EXPECT_GT(reports, 0) << sim.log();
    EXPECT_GE(requests, 2 * reports) << sim.log();
    // The session sends no `?` while `$H` is unanswered (GRBL would answer none): it waits for
    // the homing's `ok`, so nothing is lost by the controller's silence.
    EXPECT_NE(sim.log().find("motion: 0 status requests during homing, none answered"), std::string::npos) << sim.log();
    // Not a timing requirement: a guard against a client that waits out each unanswered `?`
    // (1 s each, dozens per line). Slower reports may add a few tenths of a second per rest.
    EXPECT_LT(seconds, 3 * cleanSeconds + 20) << "clean " << cleanSeconds << " s";
}

// Another program's work systems: G10 L2 offsets on G54, G55 and G59, and G55 made active by a
// startup block ($N0=G55, run after every reset and homing), or reports in work coordinates
// ($10=0). The session selects G54 and sets its own G92 frame, checks it from WCO, and scans
// the same points as on a plain controller; the offsets the other program keeps are left alone.
TEST(GantryGrbl, ScansAreTheSameWhateverWorkSystemAnotherProgramLeft) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    const CleanScan clean = cleanScan(scene, dir);
    ASSERT_TRUE(clean.ok) << clean.message;
    struct Case {
        const char* name;
        std::vector<std::string> args;
    };
    const std::vector<std::string> g10 = {"--coord-offset", "1,-612.5,-233.25", "--coord-offset", "2,-300,-150", "--coord-offset", "6,17,-4.5"};
    std::vector<std::string> g55 = g10;
    g55.insert(g55.end(), {"--startup-block", "G55"});
    std::vector<std::string> wpos = g55;
    wpos.insert(wpos.end(), {"--status-mask", "0"});
    for (const Case& c : {Case{"g10-offsets", g10}, Case{"g55-active", g55}, Case{"wpos-reports", wpos}}) {
        std::vector<std::string> args = {"--scene", scene.file, "--speed", "40"};
        args.insert(args.end(), c.args.begin(), c.args.end());
        SimProcess sim(dir.path(), args);
        ASSERT_TRUE(sim.ready()) << sim.log();
        const auto session = dir / c.name;
        const auto r = scanWithin(120, sim, session, scene.region, dir);
        ASSERT_EQ(r.exitCode, 0) << c.name << r.out << r.err << sim.log();
        EXPECT_NE(r.out.find(kFrameChecked), std::string::npos) << c.name << r.out;
        EXPECT_TRUE(acq::summariseJournal(session).complete) << c.name;
        EXPECT_EQ(slurp(session / "points.ply"), slurp(dir / "clean" / "points.ply")) << c.name;
        // The journal keeps what the controller had when the session came.
        const auto header = journalHeader(session);
        EXPECT_EQ(header["grbl_offsets"].value("G55", std::string()), "-300.000,-150.000,0.000") << header.dump();
        EXPECT_EQ(header["grbl_offsets"].value("G59", std::string()), "17.000,-4.500,0.000") << header.dump();
        // And the controller still has them: the session's frame is its own G92.
        const std::string offsets = ask(sim.motion(), "$#");
        EXPECT_NE(offsets.find("[G54:-612.500,-233.250,0.000]"), std::string::npos) << c.name << offsets;
        EXPECT_NE(offsets.find("[G55:-300.000,-150.000,0.000]"), std::string::npos) << c.name << offsets;
        EXPECT_NE(offsets.find("[G59:17.000,-4.500,0.000]"), std::string::npos) << c.name << offsets;
    }
}

// A hard limit hit before the controller was switched off leaves a switch pressed: GRBL says
// [MSG:Check Limits] and reports Pn:X. With homing the scan homes off it (GRBL's homing starts
// from a pressed switch and backs off it by $27) and succeeds; without homing it cannot move
// off it (the pin change would be ALARM:1), so the scan refuses before moving, in words.
TEST(GantryGrbl, ALimitSwitchLeftPressedIsHomedOffOrExplained) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    {
        SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "40", "--hard-limit-hit"});
        ASSERT_TRUE(sim.ready()) << sim.log();
        const auto session = dir / "homed";
        const auto r = scanWithin(120, sim, session, scene.region, dir);
        ASSERT_EQ(r.exitCode, 0) << r.out << r.err << sim.log();
        EXPECT_NE(r.out.find("[MSG:Check Limits]"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("a limit switch is pressed (Pn:X): homing starts from it"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find(kFrameChecked), std::string::npos) << r.out;
        EXPECT_TRUE(acq::summariseJournal(session).complete);
        EXPECT_EQ(sim.log().find("ALARM:1"), std::string::npos) << sim.log();
    }
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "40", "--hard-limit-hit", "--homing-disabled"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    const auto r = scanWithin(60, sim, dir / "unhomed", scene.region, dir, "--no-homing");
    EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("a limit switch is pressed (Pn:X)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("nothing was moved"), std::string::npos) << r.err;
    EXPECT_EQ(sim.log().find("left the pressed limit switch"), std::string::npos) << sim.log();
    EXPECT_EQ(acq::summariseJournal(dir / "unhomed").profiles, 0u);
}
