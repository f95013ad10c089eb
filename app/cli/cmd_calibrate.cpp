// lithoscan-cli calibrate --session DIR: the head calibration (issue 6) from a scan of the
// calibration artifact (spheres at known places, board frame): spheres fitted per head, each
// head's correction by Umeyama and point-to-plane ICP, residuals reported, the result stored as
// DIR/calibration.json, which `process` then uses. Copy that file into the session folders of
// the boards scanned afterwards (or pass --calibration to process them).
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "cli/command.h"
#include "processing/board_points.h"
#include "processing/head_calibration.h"

namespace lithoscan::cli {

void addCalibrateCommand(CLI::App& root) {
    struct Options {
        std::string session, target;
        std::vector<std::string> spheres;
        bool json = false;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = root.add_subcommand("calibrate", "Calibrate the four heads from a scan of the calibration spheres");
    cmd->add_option("--session", opt->session, "The calibration artifact's scan session folder")->required()->check(CLI::ExistingDirectory);
    cmd->add_option("--target", opt->target,
                    "The calibration artifact (lithoscan-calibration-target JSON, or the simulator's --truth file); "
                    "default: calibration-target.json in the session folder");
    cmd->add_option("--sphere", opt->spheres, "A sphere of the target as X,Y,Z,R in mm (repeat; instead of --target)");
    cmd->add_flag("--json", opt->json, "Print every head's result as JSON");
    cmd->callback([opt] {
        namespace fs = std::filesystem;
        proc::CalibrationTarget target;
        for (const auto& s : opt->spheres) {
            proc::Sphere sp;
            if (std::sscanf(s.c_str(), "%lf,%lf,%lf,%lf", &sp.centre.x(), &sp.centre.y(), &sp.centre.z(), &sp.radius) != 4)
                throw InvalidArgument("--sphere wants X,Y,Z,R (mm), not " + s);
            target.spheres.push_back(sp);
        }
        if (target.spheres.empty()) {
            const fs::path t = opt->target.empty() ? fs::path(opt->session) / "calibration-target.json" : fs::path(opt->target);
            if (!fs::exists(t))
                throw InvalidArgument("no calibration target: give --target FILE or --sphere X,Y,Z,R, or put calibration-target.json "
                                      "into the session folder");
            target = proc::readCalibrationTarget(t);
        }
        proc::SessionInfo info;
        const proc::BoardSamples samples = proc::sessionSamples(opt->session, &info);
        const proc::CalibrationResult r = proc::calibrateHeads(samples, info.factory(), target);
        if (r.ok()) proc::writeCalibration(fs::path(opt->session) / proc::kCalibrationFile, r, target);
        if (opt->json) {
            nlohmann::json heads = nlohmann::json::array();
            for (const auto& h : r.heads) {
                nlohmann::json head = proc::residualsJson(h);
                head["offset"] = {h.calibrated.offset[0], h.calibrated.offset[1], h.calibrated.offset[2]};
                head["rotation"] = {h.calibrated.rotation[0], h.calibrated.rotation[1], h.calibrated.rotation[2]};
                heads.push_back(std::move(head));
            }
            std::cout << nlohmann::json{{"session", opt->session}, {"ok", r.ok()}, {"heads", heads}, {"seconds", r.seconds}}.dump(2)
                      << "\n";
        } else {
            std::cout << "calibration from " << info.profiles << " profiles, " << target.spheres.size() << " sphere"
                      << (target.spheres.size() == 1 ? "" : "s") << ":\n";
            for (const auto& h : r.heads) {
                std::cout << "  head " << headLetter(h.head) << ": ";
                if (!h.ok) {
                    std::cout << "FAILED: " << h.message << "\n";
                    continue;
                }
                std::cout << h.spheres.size() << " spheres, " << h.points << " points; residual " << std::fixed << std::setprecision(3)
                          << h.rmsBefore << " -> " << std::setprecision(4) << h.rmsAfter << " mm rms (p95 " << h.p95After
                          << "); corrected by " << std::setprecision(3) << h.originChange << " mm, " << h.rotationChangeDegrees
                          << " deg\n";
            }
            if (r.ok()) std::cout << "wrote " << (fs::path(opt->session) / proc::kCalibrationFile).string() << "\n";
        }
        if (!r.ok()) throw Error("calibration failed for at least one head; nothing was stored");
    });
}

}  // namespace lithoscan::cli
