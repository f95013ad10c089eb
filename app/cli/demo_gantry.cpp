// The gantry part of `lithoscan-cli demo`: starts lithoscan-gantry-sim on the demo's scene,
// scans the part of the board the tools lie on with a ScanSession, and stops the simulator.
#include "cli/demo_gantry.h"

#include <chrono>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "acquisition/scan_session.h"
#include "base/error.h"
#include "io/mesh_io.h"

namespace lithoscan::cli {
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

std::string slurp(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// The simulator as a child process, stopped (SIGTERM, then SIGKILL) when this goes away.
class Child {
public:
    explicit Child(std::vector<std::string> args, const fs::path& log) {
        pid_ = ::fork();
        if (pid_ < 0) throw Error("cannot start the gantry simulator (fork failed)");
        if (pid_ == 0) {
            const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (fd >= 0) {
                ::dup2(fd, 1);
                ::dup2(fd, 2);
            }
            std::vector<char*> argv;
            for (auto& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            ::execv(argv[0], argv.data());
            ::_exit(127);
        }
    }
    ~Child() {
        ::kill(pid_, SIGTERM);
        int status = 0;
        for (int i = 0; i < 100; ++i) {
            if (::waitpid(pid_, &status, WNOHANG) == pid_) return;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
    }
    bool exited() {
        int status = 0;
        return ::waitpid(pid_, &status, WNOHANG) == pid_ ? (pid_ = -pid_, true) : false;
    }

private:
    pid_t pid_ = -1;
};

}  // namespace

bool scanOnSimulatedGantry(const synth::BoardScene& scene, const fs::path& sceneFile, const fs::path& out, double pitch) {
    const fs::path sim = findSimulator();
    if (sim.empty()) {
        std::cout << "gantry: lithoscan-gantry-sim is not next to lithoscan-cli (nor in LITHOSCAN_GANTRY_SIM): skipping the gantry scan\n";
        return false;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const fs::path motion = out / ".gantry-motion", sensors = out / ".gantry-sensors", log = out / "gantry-sim.log";
    std::error_code ec;
    fs::remove(log, ec);
    fs::remove_all(out / "gantry-session", ec);
    Child child({sim.string(), "--scene", fs::absolute(sceneFile).string(), "--speed", "100", "--motion-link", motion.string(),
                 "--sensors-link", sensors.string()},
                log);
    for (int i = 0; slurp(log).find("ready") == std::string::npos; ++i) {
        if (i > 1200 || child.exited()) throw Error("the gantry simulator did not start: " + slurp(log));
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    // The tools' bounding box, with a margin.
    acq::ScanRegion r{1e9, 1e9, -1e9, -1e9};
    for (const auto& a : scene.artifacts)
        for (const auto& p : a.footprint) {
            r.x0 = std::min(r.x0, p.x()); r.y0 = std::min(r.y0, p.y());
            r.x1 = std::max(r.x1, p.x()); r.y1 = std::max(r.y1, p.y());
        }
    r = {std::max(0.0, r.x0 - 5), std::max(0.0, r.y0 - 5), std::min(scene.boardWidth, r.x1 + 5), std::min(scene.boardDepth, r.y1 + 5)};
    acq::SessionOptions o;
    o.motionPort = motion.string();
    o.sensorsPort = sensors.string();
    o.sessionDir = out / "gantry-session";
    o.region = r;
    o.pitch = pitch;
    acq::ScanSession session(o);
    std::cout << "gantry: scanning the simulated board, " << session.plan().describe() << "\n" << std::flush;
    int lastLine = -1;
    session.onProgress([&](const acq::SessionProgress& p) {
        if (p.linesDone != lastLine) {
            lastLine = p.linesDone;
            std::cout << "  line " << p.linesDone << "/" << p.linesTotal << ", " << p.profiles << " profiles\n" << std::flush;
        }
    });
    session.run();
    const PointCloud points = session.points();
    writePointCloud(out / "board-scan.ply", points);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ostringstream secs;  // not on std::cout: its format flags would leak into the demo's table
    secs << std::fixed << std::setprecision(1) << s;
    std::cout << "gantry: " << session.plan().profilesExpected() << " profiles, " << points.size()
              << " points (heads A-D, factory calibration) -> board-scan.ply in " << secs.str() << " s\n\n";
    return true;
}

}  // namespace lithoscan::cli
