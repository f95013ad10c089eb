#include "processing/head_calibration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lithoscan::proc {

namespace {

using nlohmann::json;

Eigen::Matrix3d fromRotationVector(const Eigen::Vector3d& v) {
    const double a = v.norm();
    return a > 0 ? Eigen::AngleAxisd(a, v / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

Eigen::Vector3d toRotationVector(const Eigen::Matrix3d& R) {
    const Eigen::AngleAxisd aa(R);
    return aa.angle() * aa.axis();
}

// The head's pose as the ICP moves it: origin and the rotation of the nominal axes.
struct Pose {
    Eigen::Vector3d origin;
    Eigen::Matrix3d R;
    Eigen::Vector3d l0, w0;  // nominal lateral and laser axes

    Eigen::Vector3d lever(const Eigen::Vector4d& s) const { return R * (s[2] * l0 + s[3] * w0); }
    Eigen::Vector3d point(const Eigen::Vector4d& s) const { return Eigen::Vector3d(s[0], s[1], 0) + origin + lever(s); }
};

Pose poseOf(const acq::HeadCalibration& c, Head h) {
    const acq::HeadGeometry nominal = acq::nominalHeadGeometry(h);
    Pose p;
    p.origin = Eigen::Vector3d(c.offset[0], c.offset[1], c.offset[2]);
    p.R = fromRotationVector(Eigen::Vector3d(c.rotation[0], c.rotation[1], c.rotation[2]));
    p.l0 = nominal.lateral;
    p.w0 = nominal.laser;
    return p;
}

acq::HeadCalibration withPose(acq::HeadCalibration c, const Pose& p) {
    const Eigen::Vector3d rv = toRotationVector(p.R);
    for (int i = 0; i < 3; ++i) {
        c.offset[static_cast<std::size_t>(i)] = static_cast<float>(p.origin[i]);
        c.rotation[static_cast<std::size_t>(i)] = static_cast<float>(rv[i]);
    }
    return c;
}

double residual(const Eigen::Vector3d& p, const Sphere& s) { return (p - s.centre).norm() - s.radius; }

struct Assigned {
    std::uint32_t sample;
    int sphere;
};

HeadCalibrationResult calibrateOne(Head head, const HeadSamples& hs, const acq::HeadCalibration& reported,
                                   const CalibrationTarget& target, const CalibrationOptions& o) {
    HeadCalibrationResult r;
    r.head = head;
    r.reported = r.calibrated = reported;
    Pose pose = poseOf(reported, head);
    const Pose before = pose;

    // 1. Each sphere's points with the reported calibration, fitted robustly.
    std::vector<Assigned> assigned;
    std::vector<Eigen::Vector3d> fitted, known;
    Eigen::Vector3d carriage = Eigen::Vector3d::Zero();
    std::size_t carriageCount = 0;
    for (std::size_t k = 0; k < target.spheres.size(); ++k) {
        const Sphere& s = target.spheres[k];
        std::vector<std::uint32_t> cand;
        std::vector<Eigen::Vector3d> pts;
        for (std::size_t i = 0; i < hs.size(); ++i) {
            const Eigen::Vector3d p = pose.point(hs.s[i]);
            if ((p - s.centre).norm() < s.radius + o.searchMargin) {
                cand.push_back(static_cast<std::uint32_t>(i));
                pts.push_back(p);
            }
        }
        SphereFitOptions fo = o.fit;
        fo.fixedRadius = s.radius;
        fo.seed = o.fit.seed + k;
        const SphereFit fit = fitSphereRansac(pts, fo);
        if (!fit.ok || fit.inliers.size() < o.minSpherePoints) continue;
        SphereObservation obs;
        obs.sphere = static_cast<int>(k);
        obs.points = fit.inliers.size();
        obs.fittedBefore = fit.sphere.centre;
        obs.errorBefore = (fit.sphere.centre - s.centre).norm();
        r.spheres.push_back(obs);
        fitted.push_back(fit.sphere.centre);
        known.push_back(s.centre);
        // Keep every candidate: the ICP gates them by their distance as the pose improves.
        for (auto i : cand) assigned.push_back({i, static_cast<int>(k)});
        for (auto j : fit.inliers) {
            carriage += Eigen::Vector3d(hs.s[cand[j]][0], hs.s[cand[j]][1], 0);
            ++carriageCount;
        }
    }
    if (r.spheres.empty()) {
        r.start = "none";
        r.message = "head " + std::string(1, headLetter(head)) + " saw none of the calibration spheres";
        return r;
    }
    carriage /= static_cast<double>(carriageCount);

    // 2. The start: Umeyama on the centres when three or more spheres span a plane.
    bool spread = false;
    if (known.size() >= 3) {
        Eigen::MatrixXd K(3, static_cast<Eigen::Index>(known.size()));
        for (std::size_t i = 0; i < known.size(); ++i) K.col(static_cast<Eigen::Index>(i)) = known[i];
        const Eigen::MatrixXd centred = K.colwise() - K.rowwise().mean();
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
        spread = svd.singularValues()[1] > 1.0;  // mm: not all on one line
    }
    if (spread) {
        Eigen::MatrixXd src(3, static_cast<Eigen::Index>(known.size())), dst(3, static_cast<Eigen::Index>(known.size()));
        for (std::size_t i = 0; i < known.size(); ++i) {
            src.col(static_cast<Eigen::Index>(i)) = fitted[i];
            dst.col(static_cast<Eigen::Index>(i)) = known[i];
        }
        const Eigen::Matrix4d T = Eigen::umeyama(src, dst, false);
        const Eigen::Matrix3d R0 = T.topLeftCorner<3, 3>();
        const Eigen::Vector3d t0 = T.topRightCorner<3, 1>();
        // The rigid correction holds exactly at the mean carriage position of the sphere points.
        pose.origin = R0 * (carriage + pose.origin) + t0 - carriage;
        pose.R = R0 * pose.R;
        r.start = "umeyama";
    } else {
        Eigen::Vector3d shift = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < known.size(); ++i) shift += known[i] - fitted[i];
        pose.origin += shift / static_cast<double>(known.size());
        r.start = "translation";
    }

    // 3. Point-to-plane ICP in the head's parameters (origin, rotation of the axes).
    std::vector<double> res;
    auto statistics = [&](const Pose& p, double gate, double& rms, double& p95, std::size_t& n) {
        res.clear();
        for (const auto& a : assigned) {
            const double e = residual(p.point(hs.s[a.sample]), target.spheres[static_cast<std::size_t>(a.sphere)]);
            if (std::abs(e) < gate) res.push_back(std::abs(e));
        }
        n = res.size();
        double sum = 0;
        for (double e : res) sum += e * e;
        rms = n ? std::sqrt(sum / static_cast<double>(n)) : 0;
        if (n) {
            auto mid = res.begin() + static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(n - 1));
            std::nth_element(res.begin(), mid, res.end());
            p95 = *mid;
        } else {
            p95 = 0;
        }
    };
    for (int it = 0; it < o.maxIterations; ++it) {
        const double gate = it < 3 ? std::max(0.5, 4 * o.inlierDistance) : o.inlierDistance;
        Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
        Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
        std::size_t used = 0;
        for (const auto& a : assigned) {
            const Sphere& s = target.spheres[static_cast<std::size_t>(a.sphere)];
            const Eigen::Vector4d& smp = hs.s[a.sample];
            const Eigen::Vector3d v = pose.lever(smp);
            const Eigen::Vector3d p = Eigen::Vector3d(smp[0], smp[1], 0) + pose.origin + v;
            const Eigen::Vector3d d = p - s.centre;
            const double len = d.norm();
            const double e = len - s.radius;
            if (!(std::abs(e) < gate) || len <= 0) continue;
            const Eigen::Vector3d n = d / len;  // the tangent plane's normal at the nearest surface point
            Eigen::Matrix<double, 6, 1> J;
            J.head<3>() = n;
            J.tail<3>() = v.cross(n);
            const double w = std::abs(e) <= o.huber ? 1.0 : o.huber / std::abs(e);
            H += w * J * J.transpose();
            g += w * J * e;
            ++used;
        }
        if (used < 12) {
            r.message = "too few points near the spheres after the start";
            return r;
        }
        H.diagonal().array() += 1e-9 * H.trace();  // damping: unobservable directions stay put
        const Eigen::Matrix<double, 6, 1> step = -H.ldlt().solve(g);
        if (!step.allFinite()) {
            r.message = "the ICP's normal equations are singular";
            return r;
        }
        pose.origin += step.head<3>();
        pose.R = fromRotationVector(step.tail<3>()) * pose.R;
        r.iterations = it + 1;
        if (it >= 3 && step.head<3>().norm() < 1e-7 && step.tail<3>().norm() < 1e-9) break;
    }

    double p95 = 0;
    std::size_t n = 0;
    statistics(before, std::numeric_limits<double>::infinity(), r.rmsBefore, p95, n);
    statistics(pose, o.inlierDistance, r.rmsAfter, r.p95After, r.points);
    // Centres fitted again with the calibrated pose.
    for (auto& obs : r.spheres) {
        const Sphere& s = target.spheres[static_cast<std::size_t>(obs.sphere)];
        std::vector<Eigen::Vector3d> pts;
        for (const auto& a : assigned)
            if (a.sphere == obs.sphere) {
                const Eigen::Vector3d p = pose.point(hs.s[a.sample]);
                if (std::abs(residual(p, s)) < o.inlierDistance) pts.push_back(p);
            }
        if (const auto f = fitSphereLeastSquares(pts, s.radius, s)) {
            obs.fittedAfter = f->centre;
            obs.errorAfter = (f->centre - s.centre).norm();
        }
    }
    r.calibrated = withPose(reported, pose);
    r.originChange = (pose.origin - before.origin).norm();
    r.rotationChangeDegrees = Eigen::AngleAxisd(pose.R * before.R.transpose()).angle() * 180.0 / std::numbers::pi;
    r.ok = true;
    return r;
}

json v3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

Sphere sphereFromJson(const json& j) {
    Sphere s;
    const auto& c = j.at("centre");
    s.centre = Eigen::Vector3d(c.at(0).get<double>(), c.at(1).get<double>(), c.at(2).get<double>());
    s.radius = j.at("radius").get<double>();
    return s;
}

}  // namespace

bool CalibrationResult::ok() const {
    return std::all_of(heads.begin(), heads.end(), [](const auto& h) { return h.ok; });
}

HeadCalibrations CalibrationResult::calibrations() const {
    HeadCalibrations c;
    for (std::size_t h = 0; h < heads.size(); ++h) c[h] = heads[h].ok ? heads[h].calibrated : heads[h].reported;
    return c;
}

CalibrationResult calibrateHeads(const BoardSamples& samples, const HeadCalibrations& reported,
                                 const CalibrationTarget& target, const CalibrationOptions& options,
                                 const Progress& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    if (target.spheres.empty()) throw InvalidArgument("calibration: the target has no spheres");
    for (const auto& s : target.spheres)
        if (!(s.radius > 0)) throw InvalidArgument("calibration: a sphere of the target has no radius");
    CalibrationResult r;
    for (int h = 0; h < kHeadCount; ++h) {
        progress.throwIfCancelled();
        r.heads[static_cast<std::size_t>(h)] = calibrateOne(headFromIndex(h), samples[static_cast<std::size_t>(h)],
                                                           reported[static_cast<std::size_t>(h)], target, options);
        progress.report((h + 1) / 4.0, "calibration");
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

CalibrationTarget readCalibrationTarget(const std::filesystem::path& path) {
    std::ifstream f(path);
    if (!f) throw IoError(path, "cannot read the calibration target");
    const json j = json::parse(f, nullptr, false);
    if (j.is_discarded()) throw IoError(path, "not JSON");
    CalibrationTarget t;
    try {
        const std::string format = j.value("format", "");
        if (format == "lithoscan-calibration-target") {
            for (const auto& s : j.at("spheres")) t.spheres.push_back(sphereFromJson(s));
        } else if (format == "lithoscan-gantry-truth") {
            if (j.contains("calibration_spheres"))
                for (const auto& s : j["calibration_spheres"]) t.spheres.push_back(sphereFromJson(s));
            else if (j.contains("calibration_sphere"))
                t.spheres.push_back(sphereFromJson(j["calibration_sphere"]));
        } else {
            throw IoError(path, "not a calibration target (format lithoscan-calibration-target)");
        }
    } catch (const json::exception& e) {
        throw IoError(path, std::string("a calibration target's sphere is malformed: ") + e.what());
    }
    if (t.spheres.empty()) throw IoError(path, "the calibration target has no spheres");
    return t;
}

void writeCalibrationTarget(const std::filesystem::path& path, const CalibrationTarget& t) {
    json s = json::array();
    for (const auto& sp : t.spheres) s.push_back({{"centre", v3(sp.centre)}, {"radius", sp.radius}});
    std::ofstream f(path);
    f << json{{"format", "lithoscan-calibration-target"}, {"version", 1}, {"spheres", s}}.dump(2) << "\n";
    if (!f) throw IoError(path, "cannot write the calibration target");
}

json residualsJson(const HeadCalibrationResult& h) {
    json spheres = json::array();
    for (const auto& s : h.spheres)
        spheres.push_back({{"sphere", s.sphere}, {"points", s.points}, {"centre_error_before_mm", s.errorBefore},
                           {"centre_error_after_mm", s.errorAfter}});
    return {{"head", std::string(1, headLetter(h.head))},
            {"ok", h.ok},
            {"message", h.message},
            {"start", h.start},
            {"iterations", h.iterations},
            {"points", h.points},
            {"rms_before_mm", h.rmsBefore},
            {"rms_after_mm", h.rmsAfter},
            {"p95_after_mm", h.p95After},
            {"origin_change_mm", h.originChange},
            {"rotation_change_deg", h.rotationChangeDegrees},
            {"spheres", spheres}};
}

void writeCalibration(const std::filesystem::path& path, const CalibrationResult& r, const CalibrationTarget& t) {
    json heads = json::array();
    for (const auto& h : r.heads) {
        const auto& c = h.ok ? h.calibrated : h.reported;
        json head = residualsJson(h);
        head["offset"] = {c.offset[0], c.offset[1], c.offset[2]};
        head["rotation"] = {c.rotation[0], c.rotation[1], c.rotation[2]};
        head["flags"] = c.flags;
        head["native_points"] = c.nativePoints;
        head["native_spacing_um"] = c.nativeSpacingUm;
        head["range"] = {c.rangeMin, c.rangeMax};
        head["reported"] = {{"offset", {h.reported.offset[0], h.reported.offset[1], h.reported.offset[2]}},
                            {"rotation", {h.reported.rotation[0], h.reported.rotation[1], h.reported.rotation[2]}}};
        heads.push_back(std::move(head));
    }
    json target = json::array();
    for (const auto& sp : t.spheres) target.push_back({{"centre", v3(sp.centre)}, {"radius", sp.radius}});
    const json j = {{"format", "lithoscan-head-calibration"},
                    {"version", 1},
                    {"note", "offset and rotation as in the HELLO's calibration records (docs/protocol.md section 6); "
                             "the glass's range offset is folded into the offset along the laser"},
                    {"heads", heads},
                    {"target", target},
                    {"seconds", r.seconds}};
    const auto tmp = path.string() + ".tmp";
    {
        std::ofstream f(tmp);
        f << j.dump(2) << "\n";
        if (!f) throw IoError(path, "cannot write the calibration");
    }
    std::filesystem::rename(tmp, path);
}

HeadCalibrations readCalibration(const std::filesystem::path& path) {
    std::ifstream f(path);
    if (!f) throw IoError(path, "cannot read the head calibration");
    const json j = json::parse(f, nullptr, false);
    if (j.is_discarded() || j.value("format", "") != "lithoscan-head-calibration")
        throw IoError(path, "not a Lithoscan head calibration");
    HeadCalibrations c;
    try {
        if (j.at("heads").size() != kHeadCount) throw IoError(path, "a head calibration needs all four heads");
        for (int h = 0; h < kHeadCount; ++h) {
            const auto& e = j["heads"][static_cast<std::size_t>(h)];
            auto rec = acq::nominalCalibration(headFromIndex(h));
            for (std::size_t i = 0; i < 3; ++i) {
                rec.offset[i] = e.at("offset").at(i).get<float>();
                rec.rotation[i] = e.at("rotation").at(i).get<float>();
            }
            rec.flags = e.value("flags", rec.flags);
            rec.nativePoints = e.value("native_points", rec.nativePoints);
            rec.nativeSpacingUm = e.value("native_spacing_um", rec.nativeSpacingUm);
            if (e.contains("range")) {
                rec.rangeMin = e["range"].at(0).get<float>();
                rec.rangeMax = e["range"].at(1).get<float>();
            }
            c[static_cast<std::size_t>(h)] = rec;
        }
    } catch (const json::exception& e) {
        throw IoError(path, std::string("malformed head calibration: ") + e.what());
    }
    return c;
}

}  // namespace lithoscan::proc
