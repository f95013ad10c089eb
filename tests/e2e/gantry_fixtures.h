// What the gantry end-to-end tests share: a small board with a region around its first tool,
// `lithoscan-cli scan` against a SimProcess (bounded by timeout(1) in scanWithin: a session
// that loops reconnecting and homing never ends, and fails there), and the session's plan.
#pragma once

#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "e2e/run_command.h"
#include "e2e/sim_process.h"
#include "synthetic/board_scene.h"
#include "synthetic/scene_json.h"
#include "test_support.h"

namespace lithoscan::test {

// A small board and a region around its first tool, widened in y to three scan lines.
struct Scene {
    std::string file, region;
};

inline Scene makeScene(const ScratchDir& dir) {
    synth::BoardOptions o;
    o.artifacts = 2;
    o.seed = 11;
    o.maxLength = 60;
    const auto scene = synth::makeBoardScene(o);
    const auto path = dir / "scene.json";
    synth::writeBoardScene(path, scene);
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const auto& p : scene.artifacts[0].footprint) {
        x0 = std::min(x0, p.x()); y0 = std::min(y0, p.y());
        x1 = std::max(x1, p.x()); y1 = std::max(y1, p.y());
    }
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.1f,%.1f,%.1f,%.1f", std::max(0.0, x0 - 5), std::max(0.0, y0 - 60), std::min(1050.0, x1 + 5),
                  std::min(550.0, std::max(0.0, y0 - 60) + 170));
    return {path.string(), buf};
}

inline CommandResult scan(const SimProcess& sim, const std::filesystem::path& session, const std::string& region,
                          const ScratchDir& dir, const std::string& extra = "") {
    return runCommand(LITHOSCAN_CLI, "scan --quiet --motion '" + sim.motion() + "' --sensors '" + sim.sensors() + "' --session '" +
                                         session.string() + "' --region " + region + " --pitch 0.5 " + extra,
                      dir.path());
}

inline CommandResult scanWithin(int seconds, const SimProcess& sim, const std::filesystem::path& session, const std::string& region,
                                const ScratchDir& dir, const std::string& extra = "") {
    return runCommand("/usr/bin/timeout", "--kill-after=5 " + std::to_string(seconds) + " '" LITHOSCAN_CLI "' scan --quiet --motion '" +
                                              sim.motion() + "' --sensors '" + sim.sensors() + "' --session '" + session.string() +
                                              "' --region " + region + " --pitch 0.5 " + extra,
                      dir.path());
}

// The reference scan of the scene on a plain controller, into dir/clean: whether it worked (and
// what it printed when not) and how long it took.
struct CleanScan {
    bool ok = false;
    double seconds = 0;
    std::string message;
};

inline CleanScan cleanScan(const Scene& scene, const ScratchDir& dir) {
    SimProcess sim(dir.path(), {"--scene", scene.file, "--speed", "40"});
    if (!sim.ready()) return {false, 0, sim.log()};
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = scanWithin(120, sim, dir / "clean", scene.region, dir);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return {r.exitCode == 0, seconds, r.out + r.err};
}

// `lithoscan-cli scan` started in the background (its output to /dev/null), for a test that
// kills or stops it mid-scan. Returns the child's pid.
inline pid_t startScan(const SimProcess& sim, const std::filesystem::path& session, const std::string& region) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int devnull = ::open("/dev/null", O_WRONLY);
        ::dup2(devnull, 1);
        ::dup2(devnull, 2);
        const std::string s = session.string(), m = sim.motion(), n = sim.sensors();
        ::execl(LITHOSCAN_CLI, LITHOSCAN_CLI, "scan", "--motion", m.c_str(), "--sensors", n.c_str(), "--session", s.c_str(),
                "--region", region.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    return pid;
}

inline std::size_t expectedProfiles(const std::filesystem::path& session) {
    const auto j = nlohmann::json::parse(slurp(session / "session.json"));
    return j["profiles_expected"].get<std::size_t>();
}

}  // namespace lithoscan::test
