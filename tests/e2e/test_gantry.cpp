// The gantry end to end (issue 5, "done means"): lithoscan-gantry-sim on two pseudo-terminals,
// lithoscan-cli scan against it. A clean scan keeps every profile exactly once; faults on the
// line (corruption, drops, duplicates, a disconnect) and a SIGKILL halfway end with the same
// points; wrong, silent and garbage devices give clear errors.
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <sys/wait.h>
#include <unistd.h>
#include <cstdio>
#include <random>
#include <thread>
#include <variant>

#include <nlohmann/json.hpp>

#include "acquisition/journal.h"
#include "acquisition/pty.h"
#include "acquisition/scan_session.h"
#include "acquisition/transport.h"
#include "e2e/gantry_fixtures.h"
#include "e2e/run_command.h"
#include "e2e/sim_process.h"
#include "io/mesh_io.h"
#include "synthetic/board_scene.h"
#include "synthetic/scene_json.h"
#include "test_support.h"

using namespace lithoscan;
using lithoscan::test::runCommand;
using lithoscan::test::ScratchDir;
using lithoscan::test::SimProcess;
using lithoscan::test::Scene;
using lithoscan::test::makeScene;
using lithoscan::test::scan;
using lithoscan::test::scanWithin;
using lithoscan::test::expectedProfiles;
using lithoscan::test::CleanScan;
using lithoscan::test::cleanScan;
using lithoscan::test::startScan;

TEST(Gantry, CleanScanKeepsEveryProfileExactlyOnce) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "40"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    const auto session = dir / "clean";
    const auto r = scan(sim, session, scene.region, dir);
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err << sim.log();
    const auto summary = acq::summariseJournal(session);
    EXPECT_TRUE(summary.complete);
    EXPECT_EQ(summary.duplicates, 0u);
    EXPECT_EQ(summary.profiles, expectedProfiles(session));
    EXPECT_NE(r.out.find("duplicates dropped 0, recovered by RESEND 0, rescans 0, reconnects 0"), std::string::npos) << r.out;
    // The tool is in the region: every head measured some of it.
    const auto cloud = readPointCloud(session / "points.ply");
    ASSERT_TRUE(cloud.hasHeads());
    std::array<std::size_t, 4> perHead{};
    for (std::size_t i = 0; i < cloud.size(); ++i) ++perHead[static_cast<std::size_t>(cloud.head(i))];
    for (int h = 0; h < 4; ++h) EXPECT_GT(perHead[h], 1000u) << "head " << h;
}

TEST(Gantry, FaultsOnTheLineEndWithTheSamePoints) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    const CleanScan clean = cleanScan(scene, dir);
    ASSERT_TRUE(clean.ok) << clean.message;
    const double cleanSeconds = clean.seconds;
    // The disconnect comes about halfway through the scan (an input, not a checked timing).
    char half[32];
    std::snprintf(half, sizeof half, "%.2f", std::max(0.3, 0.45 * cleanSeconds));
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "40", "--corrupt", "1e-3", "--drop", "0.01", "--duplicate", "0.01", "--stall", "0.002",
                                "--disconnect-after", half});
    ASSERT_TRUE(sim.ready()) << sim.log();
    const auto session = dir / "faulty";
    const auto r = scan(sim, session, scene.region, dir);
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err << sim.log();
    EXPECT_NE(sim.log().find("fault: hanging up"), std::string::npos) << sim.log();
    EXPECT_NE(r.out.find("reconnects 1"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("recovered by RESEND 0,"), std::string::npos) << r.out;  // drops were recovered
    const auto summary = acq::summariseJournal(session);
    EXPECT_TRUE(summary.complete);
    EXPECT_EQ(summary.duplicates, 0u);
    EXPECT_EQ(summary.profiles, expectedProfiles(session));
    // Same points, bit for bit: the session orders them by place, not by arrival.
    EXPECT_EQ(test::slurp(session / "points.ply"), test::slurp(dir / "clean" / "points.ply"));
}

TEST(Gantry, ProfilesThatCannotBeRecoveredAreRescannedNotSkipped) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    {
        SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "40"});
        ASSERT_TRUE(sim.ready()) << sim.log();
        ASSERT_EQ(scan(sim, dir / "clean", scene.region, dir).exitCode, 0);
    }
    // A one-profile ring: a dropped profile is almost never resendable.
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "40", "--drop", "0.002", "--ring", "1"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    const auto session = dir / "lossy";
    const auto r = scan(sim, session, scene.region, dir);
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err << sim.log();
    EXPECT_NE(r.out.find("could not be recovered by RESEND: the line is rescanned"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("rescans 0,"), std::string::npos) << r.out;
    const auto summary = acq::summariseJournal(session);
    EXPECT_EQ(summary.duplicates, 0u);
    EXPECT_EQ(summary.profiles, expectedProfiles(session));
    EXPECT_EQ(test::slurp(session / "points.ply"), test::slurp(dir / "clean" / "points.ply"));
}

TEST(Gantry, ASessionPausesAndResumes) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "10"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    acq::SessionOptions o;
    o.motionPort = sim.motion();
    o.sensorsPort = sim.sensors();
    o.sessionDir = dir / "paused";
    double x0, y0, x1, y1;
    ASSERT_EQ(std::sscanf(scene.region.c_str(), "%lf,%lf,%lf,%lf", &x0, &y0, &x1, &y1), 4);
    o.region = {x0, y0, x1, y1};
    acq::ScanSession session(o);
    std::atomic<std::size_t> frames{0};
    std::atomic<bool> sawPaused{false};
    std::size_t framesWhenPaused = 0, framesAfterPause = 0;
    session.onFrame([&](const acq::SessionFrame&) { ++frames; });
    session.onProgress([&](const acq::SessionProgress& p) {
        if (p.state == acq::SessionState::Paused) sawPaused = true;
    });
    std::thread controller([&] {
        while (frames < 200) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        session.pause();
        while (!sawPaused) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let a last in-flight profile land
        framesWhenPaused = frames;
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        framesAfterPause = frames;
        session.resume();
    });
    session.run();
    controller.join();
    EXPECT_EQ(session.state(), acq::SessionState::Done);
    EXPECT_EQ(framesAfterPause, framesWhenPaused);  // the carriage stood still: no profiles
    EXPECT_EQ(frames, session.plan().profilesExpected());
}

TEST(Gantry, AScanKilledHalfwayResumesToTheSamePoints) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "15"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    const auto clean = scan(sim, dir / "clean", scene.region, dir);
    ASSERT_EQ(clean.exitCode, 0) << clean.out << clean.err;
    const auto session = dir / "killed";
    const std::size_t expected = expectedProfiles(dir / "clean");
    // Start a scan and SIGKILL it once about half the profiles are in its journal.
    const pid_t pid = startScan(sim, session, scene.region);
    std::size_t have = 0;
    for (int i = 0; i < 600 && have < expected / 2; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (std::filesystem::exists(session / "journal.lsj")) have = acq::readJournal(session / "journal.lsj").entries.size();
    }
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    const auto before = acq::summariseJournal(session);
    ASSERT_FALSE(before.complete);
    ASSERT_GT(before.profiles, 0u);
    ASSERT_LT(before.profiles, expected);
    const auto r = scan(sim, session, scene.region, dir, "--resume");
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err << sim.log();
    EXPECT_NE(r.out.find("resuming: " + std::to_string(before.profiles) + " profiles"), std::string::npos) << r.out;
    const auto after = acq::summariseJournal(session);
    EXPECT_TRUE(after.complete);
    EXPECT_EQ(after.duplicates, 0u);
    EXPECT_EQ(after.profiles, expected);
    EXPECT_EQ(test::slurp(session / "points.ply"), test::slurp(dir / "clean" / "points.ply"));
}

TEST(Gantry, AHardLimitAlarmStopsTheScanWithAResumableJournal) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "40", "--alarm-after", "3"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    const auto r = scanWithin(60, sim, dir / "s", scene.region, dir);
    EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("ALARM:1"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("hard limit"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("limit switch was hit"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("reconnecting"), std::string::npos) << r.out;
    EXPECT_FALSE(acq::summariseJournal(dir / "s").complete);
    // The controller was reset and unlocked: the same simulator, never power-cycled, finishes
    // the session from its journal (homing first, as the position was lost).
    const auto resumed = scanWithin(120, sim, dir / "s", scene.region, dir, "--resume");
    ASSERT_EQ(resumed.exitCode, 0) << resumed.out << resumed.err << sim.log();
    const auto summary = acq::summariseJournal(dir / "s");
    EXPECT_TRUE(summary.complete);
    EXPECT_EQ(summary.profiles, expectedProfiles(dir / "s"));
}

// A reset in the middle of a line (the controller's button, another program's 0x18): GRBL says
// ALARM:3 (position lost) and restarts in its alarm lock. The scan stops, named; the journal
// resumes to completion on the same controller.
TEST(Gantry, AResetMidLineStopsTheScanAndTheJournalResumes) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "40", "--reset-after", "20"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    const auto session = dir / "reset";
    const auto r = scanWithin(60, sim, session, scene.region, dir);
    EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
    EXPECT_NE(sim.log().find("fault: the controller is reset in the middle of a move"), std::string::npos) << sim.log();
    EXPECT_NE(r.err.find("ALARM:3"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("reset and unlocked; its position is lost"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("reconnecting"), std::string::npos) << r.out;
    EXPECT_FALSE(acq::summariseJournal(session).complete);
    const auto resumed = scanWithin(120, sim, session, scene.region, dir, "--resume");
    ASSERT_EQ(resumed.exitCode, 0) << resumed.out << resumed.err << sim.log();
    const auto summary = acq::summariseJournal(session);
    EXPECT_TRUE(summary.complete);
    EXPECT_EQ(summary.duplicates, 0u);
    EXPECT_EQ(summary.profiles, expectedProfiles(session));
}

// Stopping a scan (SIGINT) holds the feed and resets only once the hold is complete, as GRBL
// requires to keep its position: the controller never reports a reset while moving.
TEST(Gantry, StoppingAScanKeepsTheControllersPosition) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "10"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    const auto session = dir / "stopped";
    const pid_t pid = startScan(sim, session, scene.region);
    std::size_t have = 0;
    for (int i = 0; i < 600 && have < 500; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        if (std::filesystem::exists(session / "journal.lsj")) have = acq::readJournal(session / "journal.lsj").entries.size();
    }
    ::kill(pid, SIGINT);  // in the middle of a line's move
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1);
    EXPECT_GE(have, 500u);
    EXPECT_EQ(sim.log().find("reset while moving"), std::string::npos) << sim.log();
    // Left Idle with an empty planner, not in a feed hold that a cycle start would resume.
    {
        auto opened = acq::openTransport(sim.motion());
        ASSERT_TRUE(std::holds_alternative<std::unique_ptr<acq::Transport>>(opened));
        auto& link = *std::get<std::unique_ptr<acq::Transport>>(opened);
        ASSERT_TRUE(link.write(std::string_view("?"), std::chrono::milliseconds(500)).ok());
        std::string report;
        std::uint8_t buf[256];
        for (int i = 0; i < 40 && report.find('>') == std::string::npos; ++i) {
            const auto r = link.read(buf, std::chrono::milliseconds(50));
            if (r.ok()) report.append(reinterpret_cast<const char*>(buf), r.bytes);
        }
        EXPECT_NE(report.find("<Idle|"), std::string::npos) << report;
    }
    const auto resumed = scanWithin(120, sim, session, scene.region, dir, "--resume");
    ASSERT_EQ(resumed.exitCode, 0) << resumed.out << resumed.err << sim.log();
    EXPECT_TRUE(acq::summariseJournal(session).complete);
}

// A region beyond the travel ($130, $131) is refused before anything moves, in words.
TEST(Gantry, ARegionBeyondTheTravelIsRefusedBeforeAnyMove) {
    ScratchDir dir;
    SimProcess sim(dir.path(), {"--artifacts", "0", "--speed", "40", "--max-travel", "600,400"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    const auto r = scanWithin(60, sim, dir / "beyond", "0,0,400,420", dir);
    EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("does not fit the gantry's travel"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("$131=400.0"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("ALARM"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("homed"), std::string::npos) << r.out;  // not even homing
}

// The controller's own soft limit, with the session's check off (a controller whose $130 is
// wrong would get there): ALARM:2 ends the scan at once, named, the journal intact.
TEST(Gantry, ARegionBeyondTheTravelEndsAtTheSoftLimitWithTheJournalIntact) {
    ScratchDir dir;
    // A gantry whose travel ends at y = 360 on the board: the seventh line (y = 390) is beyond it.
    SimProcess sim(dir.path(), {"--artifacts", "0", "--speed", "40", "--max-travel", "600,400"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    acq::SessionOptions o;
    o.motionPort = sim.motion();
    o.sensorsPort = sim.sensors();
    o.sessionDir = dir / "beyond";
    o.region = {0, 0, 400, 420};
    o.checkTravel = false;
    std::vector<std::string> logLines;
    auto failure = std::async(std::launch::async, [&]() -> std::string {
        acq::ScanSession session(o);
        session.onLog([&](std::string_view l) { logLines.emplace_back(l); });
        try {
            session.run();
        } catch (const Error& e) {
            return e.what();
        }
        return "the session completed";
    });
    // A session that reconnects and homes into the alarm for ever never gets here.
    ASSERT_EQ(failure.wait_for(std::chrono::seconds(60)), std::future_status::ready) << sim.log();
    const std::string why = failure.get();
    EXPECT_NE(why.find("ALARM:2"), std::string::npos) << why;
    EXPECT_NE(why.find("soft limit"), std::string::npos) << why;
    EXPECT_NE(why.find("--resume"), std::string::npos) << why;
    for (const auto& l : logLines) EXPECT_EQ(l.find("reconnecting"), std::string::npos) << l;  // the silence is no lost link
    // The six lines within the travel are in the journal, complete and readable.
    const auto summary = acq::summariseJournal(o.sessionDir);
    EXPECT_FALSE(summary.complete);
    EXPECT_EQ(summary.linesDone, 6u);
    EXPECT_EQ(summary.duplicates, 0u);
    EXPECT_EQ(summary.profiles, expectedProfiles(o.sessionDir) / 7 * 6);
    // The controller was left reset and unlocked: a region within the travel scans at once.
    const auto next = scanWithin(60, sim, dir / "within", "0,0,300,100", dir);
    ASSERT_EQ(next.exitCode, 0) << next.out << next.err << sim.log();
    EXPECT_TRUE(acq::summariseJournal(dir / "within").complete);
}

// Scans succeed whatever work offset the controller had and whichever way it homes: the session
// sets and checks its own work frame, and the points are the same, bit for bit.
TEST(Gantry, ScansAreTheSameWhateverOffsetOrHomingDirectionTheControllerHad) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    const CleanScan clean = cleanScan(scene, dir);
    ASSERT_TRUE(clean.ok) << clean.message;
    struct Case {
        const char* name;
        std::vector<std::string> args;
    };
    for (const Case& c : {Case{"offset", {"--work-offset", "-612.5,-233.25"}}, Case{"min-homing", {"--homing-dir-mask", "3", "--work-offset", "100,50"}}}) {
        std::vector<std::string> args = {"--scene", scene.file, "--speed", "40"};
        args.insert(args.end(), c.args.begin(), c.args.end());
        SimProcess sim(dir.path(), args);
        ASSERT_TRUE(sim.ready()) << sim.log();
        const auto session = dir / c.name;
        const auto r = scanWithin(120, sim, session, scene.region, dir);
        ASSERT_EQ(r.exitCode, 0) << c.name << r.out << r.err << sim.log();
        EXPECT_NE(r.out.find("work frame: the board's corner is at machine position -1090.000, -590.000 (WCO checked)"), std::string::npos)
            << c.name << r.out;
        EXPECT_EQ(test::slurp(session / "points.ply"), test::slurp(dir / "clean" / "points.ply")) << c.name;
        // The journal keeps the settings and the offsets the controller had when we came.
        const auto journal = acq::readJournal(session / "journal.lsj");
        ASSERT_FALSE(journal.entries.empty());
        const auto header = nlohmann::json::parse(std::string(journal.entries.front().payload.begin(), journal.entries.front().payload.end()));
        EXPECT_EQ(header["grbl_offsets"].value("G54", std::string()), c.args[c.args.size() - 1] == "100,50" ? "100.000,50.000,0.000" : "-612.500,-233.250,0.000")
            << header.dump();
        EXPECT_EQ(header["grbl_settings"].value("$130", std::string()), "1130.000");
    }
}

// Issue 16: GRBL's default $22=0 (no limit switches). `scan` sends no $H (GRBL would answer
// error:5), explains, and proceeds only with --no-homing, from where the carriage stands.
TEST(Gantry, WithoutHomingTheScanExplainsAndProceedsOnlyWhenAsked) {
    ScratchDir dir;
    const Scene scene = makeScene(dir);
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "40", "--homing-disabled"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    auto r = scanWithin(60, sim, dir / "refused", scene.region, dir);
    EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("homing is disabled ($22=0)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--no-homing"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("error 5"), std::string::npos) << r.err;  // no $H was sent
    EXPECT_EQ(acq::summariseJournal(dir / "refused").profiles, 0u);

    const auto session = dir / "unhomed";
    r = scanWithin(120, sim, session, scene.region, dir, "--no-homing");
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err << sim.log();
    EXPECT_NE(r.out.find("start position is the board's origin"), std::string::npos) << r.out;
    const auto summary = acq::summariseJournal(session);
    EXPECT_TRUE(summary.complete);
    EXPECT_EQ(summary.profiles, expectedProfiles(session));
    const auto j = nlohmann::json::parse(test::slurp(session / "session.json"));
    EXPECT_EQ(j.value("origin", std::string()), "start position");
    EXPECT_FALSE(j.value("calibration_reusable_after_power_cycle", true));
    // The journal keeps the controller's settings as read at connect.
    const auto journal = acq::readJournal(session / "journal.lsj");
    ASSERT_FALSE(journal.entries.empty());
    const auto& head = journal.entries.front();
    ASSERT_EQ(head.type, acq::JournalRecord::Header);
    const auto header = nlohmann::json::parse(std::string(head.payload.begin(), head.payload.end()));
    EXPECT_EQ(header["grbl_settings"].value("$22", std::string()), "0");
    EXPECT_EQ(header.value("origin", std::string()), "start position");
}

TEST(Gantry, AHomedSessionIsMarkedSo) {
    ScratchDir dir;
    SimProcess sim(dir.path(), {"--artifacts", "0", "--speed", "40"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    // --no-homing on a controller with homing enabled changes nothing: it homes.
    const auto r = scanWithin(60, sim, dir / "homed", "0,0,100,50", dir, "--no-homing");
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("homing anyway"), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(test::slurp(dir / "homed" / "session.json"));
    EXPECT_EQ(j.value("origin", std::string()), "homed");
    EXPECT_TRUE(j.value("calibration_reusable_after_power_cycle", false));
}

TEST(Gantry, WrongSilentAndGarbageDevicesGiveClearErrors) {
    ScratchDir dir;
    SimProcess sim(dir.path(), {"--artifacts", "0"});
    ASSERT_TRUE(sim.ready()) << sim.log();
    const std::string region = "0,0,100,100";
    auto cli = [&](const std::string& motion, const std::string& sensors, const std::string& name) {
        return runCommand(LITHOSCAN_CLI, "scan --motion '" + motion + "' --sensors '" + sensors + "' --session '" + (dir / name).string() +
                                             "' --region " + region,
                          dir.path());
    };
    // Swapped ports.
    auto r = cli(sim.sensors(), sim.motion(), "swapped");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("ports look swapped"), std::string::npos) << r.err;
    // A port nobody answers on.
    acq::PtyMaster silent;
    r = cli(sim.motion(), silent.slavePath(), "silent");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("does not answer"), std::string::npos) << r.err;
    r = cli(silent.slavePath(), sim.sensors(), "silent-motion");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("does not answer like a GRBL controller"), std::string::npos) << r.err;
    // Line noise on the sensor port.
    acq::PtyMaster noisy;
    std::atomic<bool> stop{false};
    std::thread noise([&] {
        std::mt19937 rng(5);
        std::vector<std::uint8_t> junk(256);
        while (!stop) {
            for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
            noisy.write(junk, std::chrono::milliseconds(50));
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    });
    r = cli(sim.motion(), noisy.slavePath(), "noisy");
    stop = true;
    noise.join();
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("not the sensor-hub protocol"), std::string::npos) << r.err;
    // A port that does not exist.
    r = cli((dir / "nope").string(), sim.sensors(), "nope");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("cannot open the motion port"), std::string::npos) << r.err;
}

TEST(Gantry, PortsListsOrExplains) {
    ScratchDir dir;
    const auto r = runCommand(LITHOSCAN_CLI, "ports", dir.path());
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_FALSE(r.out.empty());
}

TEST(Gantry, SessionFolderMistakesAreCaughtBeforeTouchingTheGantry) {
    ScratchDir dir;
    auto cli = [&](const std::string& args) { return runCommand(LITHOSCAN_CLI, "scan --motion /nonexistent/m --sensors /nonexistent/s " + args, dir.path()); };
    auto r = cli("--session '" + (dir / "s").string() + "' --region 1,2,3");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("X0,Y0,X1,Y1"), std::string::npos) << r.err;
    r = cli("--session '" + (dir / "s").string() + "' --pitch 0.3");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("pitch must be"), std::string::npos) << r.err;
    r = cli("--session '" + (dir / "none").string() + "' --resume");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("no session to resume"), std::string::npos) << r.err;
    std::filesystem::create_directories(dir / "used");
    { acq::JournalWriter w(dir / "used" / "journal.lsj", true); }
    r = cli("--session '" + (dir / "used").string() + "'");
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("already holds a scan session: use --resume"), std::string::npos) << r.err;
}
