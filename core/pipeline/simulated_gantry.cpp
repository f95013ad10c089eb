#include "pipeline/simulated_gantry.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>

#include "acquisition/scan_session.h"
#include "base/error.h"

namespace lithoscan::pipeline {
namespace {

namespace fs = std::filesystem;

fs::path findSimulator() {
    if (const char* env = std::getenv("LITHOSCAN_GANTRY_SIM")) return env;
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return {};
    const fs::path sim = self.parent_path() / "lithoscan-gantry-sim";
    return fs::exists(sim) ? sim : fs::path();
}

}  // namespace

std::vector<std::string> SimulatedGantry::argv(std::vector<std::string> args, const fs::path& motion, const fs::path& sensors) {
    const fs::path sim = findSimulator();
    if (sim.empty())
        throw Error("lithoscan-gantry-sim is neither next to this program nor named by LITHOSCAN_GANTRY_SIM: build it "
                    "(make run builds it)");
    args.insert(args.begin(), {sim.string(), "--motion-link", motion.string(), "--sensors-link", sensors.string()});
    return args;
}

SimulatedGantry::SimulatedGantry(const fs::path& workDir, const std::string& name, std::vector<std::string> args)
    : motion_(workDir / ("." + name + "-motion")),
      sensors_(workDir / ("." + name + "-sensors")),
      child_(argv(std::move(args), motion_, sensors_), workDir / (name + "-sim.log")) {
    // The simulator builds its scene before the links appear; it says "ready" then.
    if (!child_.waitForLog("ready", 60)) throw Error("the gantry simulator did not start: " + child_.log());
}

PointCloud scanOnGantry(const SimulatedGantry& gantry, const acq::ScanRegion& region, double pitch, const fs::path& sessionDir,
                        const std::function<void(int, int)>& onLine) {
    std::error_code ec;
    fs::remove_all(sessionDir, ec);
    acq::SessionOptions o;
    o.motionPort = gantry.motion();
    o.sensorsPort = gantry.sensors();
    o.sessionDir = sessionDir;
    o.region = region;
    o.pitch = pitch;
    acq::ScanSession session(o);
    int lastLine = -1;
    session.onProgress([&](const acq::SessionProgress& p) {
        if (p.linesDone != lastLine && onLine) onLine(p.linesDone, p.linesTotal);
        lastLine = p.linesDone;
    });
    session.run();
    return session.points();
}

const std::vector<std::string> kDemoSpheres = {"130,112", "200,160,30", "270,140", "160,205,20", "250,200"};
const acq::ScanRegion kDemoSphereRegion{60, 80, 340, 240};

std::vector<std::string> demoSphereArgs(const fs::path& truthFile) {
    std::vector<std::string> args = {"--artifacts", "0", "--truth", truthFile.string()};
    for (const auto& s : kDemoSpheres) args.insert(args.end(), {"--calibration-sphere", s});
    return args;
}

acq::ScanRegion regionAround(const synth::BoardScene& scene, double margin) {
    acq::ScanRegion r{1e9, 1e9, -1e9, -1e9};
    for (const auto& a : scene.artifacts)
        for (const auto& p : a.footprint) {
            r.x0 = std::min(r.x0, p.x());
            r.y0 = std::min(r.y0, p.y());
            r.x1 = std::max(r.x1, p.x());
            r.y1 = std::max(r.y1, p.y());
        }
    return {std::max(0.0, r.x0 - margin), std::max(0.0, r.y0 - margin), std::min(scene.boardWidth, r.x1 + margin),
            std::min(scene.boardDepth, r.y1 + margin)};
}

}  // namespace lithoscan::pipeline
