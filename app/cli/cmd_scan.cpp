// lithoscan-cli scan: a headless scan session (core/acquisition/scan_session.h) on the gantry
// or its simulator. Prints progress; exit 0 only when the session is complete, 1 otherwise
// (the journal in --session is kept and --resume continues it). SIGINT or SIGTERM stop it
// cleanly at the next check.
#include <csignal>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stop_token>

#include "acquisition/scan_session.h"
#include "base/error.h"
#include "cli/command.h"
#include "io/mesh_io.h"

namespace lithoscan::cli {
namespace {

std::stop_source* gStop = nullptr;
void onSignal(int) {
    if (gStop) gStop->request_stop();
}

std::string clock(double s) {
    if (s < 0) return "--:--";
    const long t = std::lround(s);
    char b[32];
    std::snprintf(b, sizeof b, "%02ld:%02ld", t / 60, t % 60);
    return b;
}

struct ScanArgs {
    std::string motion, sensors, session, region;
    double pitch = 0.5;
    bool resume = false, quiet = false, noHoming = false;
};

void runScan(const ScanArgs& a) {
    acq::SessionOptions o;
    o.motionPort = a.motion;
    o.sensorsPort = a.sensors;
    o.sessionDir = a.session;
    o.pitch = a.pitch;
    o.resume = a.resume;
    o.noHoming = a.noHoming;
    if (!a.region.empty()) {
        acq::ScanRegion r;
        char extra;
        if (std::sscanf(a.region.c_str(), "%lf,%lf,%lf,%lf%c", &r.x0, &r.y0, &r.x1, &r.y1, &extra) != 4)
            throw CLI::ValidationError("--region", "expects X0,Y0,X1,Y1 in mm, e.g. 0,0,300,200");
        o.region = r;
    }
    acq::ScanSession session(o);
    std::cout << "scan: " << session.plan().describe() << "\n" << std::flush;
    session.onLog([](std::string_view s) { std::cout << "  " << s << "\n" << std::flush; });
    std::string lastMessage;
    session.onProgress([&](const acq::SessionProgress& p) {
        if (a.quiet && p.message == lastMessage) return;
        lastMessage = p.message;
        std::cout << std::fixed << std::setprecision(1) << std::setw(5) << 100.0 * p.fraction << "%  line " << p.linesDone << "/"
                  << p.linesTotal << "  " << p.profiles << "/" << p.profilesExpected << " profiles  " << clock(p.secondsLeft)
                  << " left  [" << acq::sessionStateName(p.state) << "] " << p.message << "\n"
                  << std::flush;
    });
    std::stop_source stop;
    gStop = &stop;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    session.run(stop.get_token());
    gStop = nullptr;
    const auto& s = session.stats();
    const auto points = session.points();
    const auto out = std::filesystem::path(a.session) / "points.ply";
    writePointCloud(out, points);
    std::cout << "scan complete: " << session.plan().profilesExpected() << " profiles (" << s.resumedProfiles
              << " from the journal), " << points.size() << " points -> " << out.string() << "\n"
              << "  duplicates dropped " << s.streamDuplicates + s.duplicatesDropped << ", recovered by RESEND " << s.resendRecovered
              << ", rescans " << s.rescans << ", reconnects " << s.reconnects << ", undecodable frames " << s.decodeErrors << "\n";
}

}  // namespace

void addScanCommand(CLI::App& root) {
    auto args = std::make_shared<ScanArgs>();
    CLI::App* cmd = root.add_subcommand("scan", "Scan the board on the gantry (or lithoscan-gantry-sim) into a session folder");
    cmd->add_option("--motion", args->motion, "Serial port of the GRBL motion controller")->required();
    cmd->add_option("--sensors", args->sensors, "Serial port of the sensor hub")->required();
    cmd->add_option("--session", args->session, "Session folder (journal, points.ply)")->required();
    cmd->add_option("--region", args->region, "Scan only X0,Y0,X1,Y1 (mm, board frame)");
    cmd->add_option("--pitch", args->pitch, "Distance between profiles and between their samples, mm (0.1 .. 6.4)");
    cmd->add_flag("--resume", args->resume, "Continue the session in --session from its journal");
    cmd->add_flag("--no-homing", args->noHoming,
                  "For a controller with homing disabled ($22=0): take the carriage's position at the start as the board's "
                  "origin (session.json marks the session: its calibration does not survive a power cycle)");
    cmd->add_flag("--quiet", args->quiet, "Print a progress line only when the activity changes");
    cmd->callback([args] { runScan(*args); });
}

}  // namespace lithoscan::cli
