// lithoscan-gantry-sim: the four-head gantry on two pseudo-terminals (DESIGN.md section 5).
// The motion link speaks GRBL 1.1 (sim_motion.h), the sensor link the sensor-hub protocol of
// docs/protocol.md (sim_hub.h); the heads measure a synthetic board scene (sim_optics.h).
// Runs until SIGINT or SIGTERM. One thread polls both links, so motion and triggers never race.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>
#include <poll.h>

#include "acquisition/pty.h"
#include "base/error.h"
#include "gantry-sim/sim_hub.h"
#include "gantry-sim/sim_motion.h"
#include "gantry-sim/sim_optics.h"
#include "gantry-sim/sim_scene.h"
#include "synthetic/board_scene.h"
#include "synthetic/scene_json.h"

namespace {

std::atomic<bool> gStop{false};
void onSignal(int) { gStop = true; }

using Clock = std::chrono::steady_clock;

}  // namespace

int main(int argc, char** argv) {
    using namespace lithoscan;
    CLI::App app{"lithoscan-gantry-sim: a simulated four-head laser gantry on two pseudo-terminals"};
    app.name("lithoscan-gantry-sim");
    int artifacts = 5;
    std::uint64_t seed = 1, calibSeed = 7;
    std::string sceneFile, motionLink, sensorsLink, truthFile;
    std::vector<std::string> sphereAt;
    double speed = 1.0, disconnectAfter = -1, alarmAfter = -1, resetAfter = -1;
    sim::FaultOptions faults;
    sim::OpticsOptions optics;
    bool noHoming = false;
    std::string maxTravel, workOffset;
    int homingDirMask = 0;
    std::vector<std::string> coordOffsets;
    double reportIntervalMs = 0;
    app.add_option("--artifacts", artifacts, "Stone tools on the synthetic board")->check(CLI::Range(0, 400));
    app.add_option("--seed", seed, "Seed of the synthetic board");
    app.add_option("--scene", sceneFile, "Scan this board scene file instead (lithoscan-board-scene JSON)");
    app.add_option("--calibration-sphere", sphereAt, "Place a 25 mm calibration sphere at X,Y (on the glass) or X,Y,Z (centre height, on a stand-off that is not simulated); repeat for more");
    app.add_option("--motion-link", motionLink, "Make a symlink to the motion pty here");
    app.add_option("--sensors-link", sensorsLink, "Make a symlink to the sensor-hub pty here");
    app.add_option("--speed", speed, "Simulated time runs this many times faster than the clock")->check(CLI::PositiveNumber);
    app.add_option("--corrupt", faults.corrupt, "Probability per byte from the hub of being corrupted")->check(CLI::Range(0.0, 1.0));
    app.add_option("--drop", faults.drop, "Probability per profile of being dropped (it stays resendable)")->check(CLI::Range(0.0, 1.0));
    app.add_option("--duplicate", faults.duplicate, "Probability per profile of being sent twice")->check(CLI::Range(0.0, 1.0));
    app.add_option("--stall", faults.stall, "Probability per profile that the hub stalls for --stall-ms")->check(CLI::Range(0.0, 1.0));
    app.add_option("--stall-ms", faults.stallMs, "Length of a stall, ms");
    app.add_option("--fault-seed", faults.seed, "Seed of the fault injection");
    app.add_option("--ring", faults.ringSize, "Profiles the hub keeps for RESEND (a small ring makes losses unrecoverable)")
        ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20));
    app.add_option("--disconnect-after", disconnectAfter, "Hang up both links this many seconds after the first HELLO, once; then accept a reconnect");
    app.add_option("--alarm-after", alarmAfter, "Raise a hard-limit alarm in the first move after this many simulated seconds");
    app.add_option("--reset-after", resetAfter, "Reset the motion controller (as its reset button would) in the first move after this many simulated seconds");
    app.add_option("--noise", optics.noiseSigma, "Gaussian range noise, mm");
    app.add_option("--dropout", optics.dropout, "Probability of a missing return per sample");
    app.add_option("--calibration-seed", calibSeed, "Seed of the heads' factory calibration and its deliberate errors (0: exact)");
    app.add_option("--truth", truthFile, "Write the heads' true poses and the optics' parameters to this JSON file");
    app.add_flag("--homing-disabled,--no-homing", noHoming,
                 "Homing disabled ($22=0, GRBL's default): no $H, no soft limits, the carriage at the board's corner at power-on");
    app.add_option("--work-offset", workOffset, "A G54 offset X,Y (machine frame, mm) left by another program")->type_name("X,Y");
    app.add_option("--homing-dir-mask", homingDirMask, "$23: bit 0 homes X, bit 1 homes Y towards the minimum end (default 0: the maximum)")
        ->check(CLI::Range(0, 7));
    app.add_option("--max-travel", maxTravel, "The travel in X,Y mm from the home corner ($130, $131; default 1130,630): "
                                              "a smaller gantry, whose soft limits a large region exceeds");
    sim::MotionOptions mo;
    app.add_option("--coord-offset", coordOffsets, "G10 L2 P<P> X Y done by another program (kept in EEPROM): P,X,Y with P 1..6 for G54..G59; repeat for more")
        ->type_name("P,X,Y");
    app.add_option("--startup-block", mo.startupBlocks, "A startup block ($N0, $N1) another program stored, e.g. G55: run after every reset and homing")
        ->type_name("LINE");
    app.add_option("--status-mask", mo.statusMask, "$10: 1 reports MPos (GRBL's default), 0 WPos; +2 adds the buffer state (Bf:)")->check(CLI::Range(0, 3));
    app.add_option("--pull-off", mo.pullOff, "$27: homing backs off the switches by this many mm (GRBL's default 1)")->check(CLI::Range(0.0, 20.0));
    app.add_flag("--limit-pressed,--hard-limit-hit", mo.limitPressed,
                 "Power on with the carriage on the X limit switch of the homing end, as a hard limit left it: [MSG:Check Limits] after "
                 "every reset, Pn:X, and ALARM:1 when anything but homing moves it off");
    app.add_option("--report-interval", reportIntervalMs, "Serve at most one status report every MS ms: a busy controller that merges more '?'")
        ->check(CLI::Range(0.0, 5000.0));
    CLI11_PARSE(app, argc, argv);

    try {
        synth::BoardScene scene;
        if (!sceneFile.empty()) {
            scene = synth::readBoardScene(sceneFile);
        } else if (artifacts > 0) {
            synth::BoardOptions bo;
            bo.artifacts = artifacts;
            bo.seed = seed;
            scene = synth::makeBoardScene(bo);
        }
        IndexedMesh mesh = scene.artifacts.empty() ? IndexedMesh{} : synth::makeBoardMesh(scene).mesh;
        std::optional<sim::CalibrationSphere> sphere;
        std::vector<sim::CalibrationSphere> spheres;
        for (const auto& at : sphereAt) {
            sim::CalibrationSphere s;
            const int got = std::sscanf(at.c_str(), "%lf,%lf,%lf", &s.x, &s.y, &s.z);
            if (got < 2) throw InvalidArgument("--calibration-sphere wants X,Y or X,Y,Z");
            sim::appendMesh(mesh, sim::sphereMesh(s));
            if (!sphere) sphere = s;
            spheres.push_back(s);
        }
        const sim::SimHeads heads = sim::makeSimHeads(calibSeed);
        mo.homingRequired = !noHoming;
        mo.reportInterval = reportIntervalMs / 1000.0 * speed;  // simulated seconds
        for (const auto& c : coordOffsets) {
            int p = 0;
            double x = 0, y = 0;
            if (std::sscanf(c.c_str(), "%d,%lf,%lf", &p, &x, &y) != 3 || p < 1 || p > 6)
                throw InvalidArgument("--coord-offset wants P,X,Y with P 1..6 (G54..G59), e.g. 2,-300,-150");
            mo.coordSystems[static_cast<std::size_t>(p - 1)] = std::array<double, 2>{x, y};
        }
        mo.alarmAfter = alarmAfter;
        mo.resetAfter = resetAfter;
        mo.homingDirMask = homingDirMask;
        if (!workOffset.empty() && std::sscanf(workOffset.c_str(), "%lf,%lf", &mo.g54X, &mo.g54Y) != 2)
            throw InvalidArgument("--work-offset wants X,Y in mm, e.g. -500,-300");
        if (!maxTravel.empty()) {
            double tx = 0, ty = 0;
            if (std::sscanf(maxTravel.c_str(), "%lf,%lf", &tx, &ty) != 2 || tx <= 0 || ty <= 0)
                throw InvalidArgument("--max-travel wants X,Y in mm, e.g. 600,400");
            mo.xMax = mo.xMin + tx;
            mo.yMax = mo.yMin + ty;
        }
        sim::ProfileCaster caster(mesh, heads.truth, optics, mo.xMin, mo.xMax);
        if (!truthFile.empty()) {
            sim::TruthInfo t{&heads, optics.glassThickness, optics.refractiveIndex, optics.noiseSigma, optics.dropout, {}, sphere, spheres};
            for (int h = 2; h < 4; ++h)
                t.refraction[h] = sim::refractionOffset(optics, std::acos(std::min(1.0, std::abs(heads.truth[h].laser.z()))));
            sim::writeTruth(truthFile, t);
        }

        acq::PtyMaster motionPty(motionLink), sensorsPty(sensorsLink);
        std::cout << "motion: " << (motionLink.empty() ? motionPty.slavePath() : motionLink) << " -> " << motionPty.slavePath() << "\n"
                  << "sensors: " << (sensorsLink.empty() ? sensorsPty.slavePath() : sensorsLink) << " -> " << sensorsPty.slavePath() << "\n"
                  << "scene: " << scene.artifacts.size() << " artifacts, " << caster.triangleCount() << " triangles\n"
                  << "ready" << std::endl;

        std::signal(SIGINT, onSignal);
        std::signal(SIGTERM, onSignal);
        std::signal(SIGPIPE, SIG_IGN);

        const auto t0 = Clock::now();
        auto wall = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
        Clock::time_point stallUntil{};

        sim::GrblSim grbl(mo, [&](const std::string& s) {
            motionPty.write(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()), std::chrono::milliseconds(500));
        });
        sim::HubSim hub(
            caster, std::vector<acq::HeadCalibration>(heads.reported.begin(), heads.reported.end()), faults,
            [&](const std::vector<std::uint8_t>& w) {
                if (Clock::now() < stallUntil) std::this_thread::sleep_until(stallUntil);
                sensorsPty.write(w, std::chrono::milliseconds(2000));
            },
            [&](int ms) { stallUntil = Clock::now() + std::chrono::milliseconds(ms); });
        grbl.onSegment([&](const sim::MotionSegment& s) { hub.onSegment(s); });
        grbl.onNote([](const std::string& s) { std::cout << "motion: " << s << std::endl; });

        bool motionClient = false, sensorsClient = false, disconnected = false;
        double firstHello = -1;
        auto nextClientCheck = Clock::now();
        auto last = Clock::now();
        std::uint8_t buf[4096];
        while (!gStop) {
            // Poll only the links that have a client; a master without one polls as hung up at
            // once, so those are retried every 20 ms instead of spinning.
            pollfd fds[2];
            int n = 0, mi = -1, si = -1;
            const bool recheck = Clock::now() >= nextClientCheck;
            if (motionClient || recheck) { mi = n; fds[n++] = {motionPty.fd(), POLLIN, 0}; }
            if (sensorsClient || recheck) { si = n; fds[n++] = {sensorsPty.fd(), POLLIN, 0}; }
            if (recheck) nextClientCheck = Clock::now() + std::chrono::milliseconds(20);
            if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
            else ::poll(fds, static_cast<nfds_t>(n), 2);
            auto service = [&](int idx, acq::PtyMaster& pty, bool& client, bool isMotion) {
                if (idx < 0) return;
                if (fds[idx].revents == 0) return;
                const auto r = pty.read(buf, std::chrono::milliseconds(0));
                if (r.ok()) {
                    client = true;
                    if (isMotion) grbl.receive(buf, r.bytes);
                    else {
                        if (firstHello < 0) firstHello = wall();
                        hub.receive(buf, r.bytes, wall());
                    }
                } else if (r.status == acq::IoStatus::Disconnected) {
                    if (client && !isMotion) hub.linkDown();
                    // What the client's polling met: GRBL merges '?' (one report for all that
                    // came before it) and answers none during homing.
                    if (client && isMotion)
                        std::cout << "motion: client left: " << grbl.statusRequests() << " status requests, " << grbl.statusReports()
                                  << " reports" << std::endl;
                    client = false;
                }
            };
            service(mi, motionPty, motionClient, true);
            service(si, sensorsPty, sensorsClient, false);
            const auto now = Clock::now();
            // At most 10 ms of wall time per turn: the hub's bursts stay short, so requests
            // (RESEND, STOP) and heartbeats are served promptly. A host that cannot keep up
            // slows simulated time down instead of letting the hub's backlog grow.
            grbl.advance(std::min(0.01, std::chrono::duration<double>(now - last).count()) * speed);
            last = now;
            hub.tick(wall());
            if (disconnectAfter >= 0 && !disconnected && firstHello >= 0 && wall() - firstHello >= disconnectAfter) {
                disconnected = true;
                std::cout << "fault: hanging up both links" << std::endl;
                motionPty.hangUpAndReopen();
                sensorsPty.hangUpAndReopen();
                grbl.powerGlitch();
                hub.linkDown();
                motionClient = sensorsClient = false;
                std::cout << "motion: " << motionPty.slavePath() << "\nsensors: " << sensorsPty.slavePath() << std::endl;
            }
        }
        std::cout << "stopped: " << hub.profilesSent() << " profiles sent" << std::endl;
        return 0;
    } catch (const Error& e) {
        std::cerr << "lithoscan-gantry-sim: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "lithoscan-gantry-sim: internal error: " << e.what() << "\n";
        return 1;
    }
}
