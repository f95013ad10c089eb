// Sphere fitting and head calibration against heads whose true poses are known (the errors the
// simulator puts into the factory calibration: up to 0.3 mm and 2 mrad per axis, plus the
// glass's 3 mm range offset for heads C and D). Done means: 0.02 mm and 0.01 degrees.
#include "processing/head_calibration.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "test_support.h"
#include "unit/processing/sphere_scan.h"

using namespace lithoscan;

namespace {

double degreesBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

// Five spheres of the target: on the glass and on stand-offs, across and between two lines.
std::vector<proc::Sphere> fiveSpheres() {
    return {{{130, 112, 12.5}, 12.5}, {{200, 160, 30}, 12.5}, {{270, 140, 12.5}, 12.5},
            {{160, 205, 20}, 12.5}, {{250, 200, 12.5}, 12.5}};
}

test::SphereScan calibrationScan() {
    test::SphereScan s;
    s.lineY = {130, 190};
    s.x0 = 60;
    s.x1 = 340;
    return s;
}

}  // namespace

TEST(SphereFit, ThroughFourPoints) {
    const proc::Sphere truth{{1, 2, 3}, 5};
    const auto s = proc::sphereThrough({6, 2, 3}, {1, 7, 3}, {1, 2, 8}, {-4, 2, 3});
    ASSERT_TRUE(s);
    EXPECT_NEAR((s->centre - truth.centre).norm(), 0, 1e-9);
    EXPECT_NEAR(s->radius, 5, 1e-9);
    EXPECT_FALSE(proc::sphereThrough({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}));
}

TEST(SphereFit, RansacIgnoresOutliersOnACap) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0, 0.02);
    std::uniform_real_distribution<double> u(0, 1);
    const proc::Sphere truth{{10, -5, 12.5}, 12.5};
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 3000; ++i) {  // the upper 60 degrees cap, as one head sees it
        const double th = std::acos(1 - u(rng) * 0.5), ph = 2 * std::numbers::pi * u(rng);
        const Eigen::Vector3d d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
        pts.push_back(truth.centre + (truth.radius + noise(rng)) * d);
    }
    for (int i = 0; i < 1000; ++i) pts.push_back(truth.centre + Eigen::Vector3d(40 * u(rng) - 20, 40 * u(rng) - 20, 30 * u(rng)));
    for (double fixed : {0.0, 12.5}) {
        proc::SphereFitOptions o;
        o.fixedRadius = fixed;
        const proc::SphereFit f = proc::fitSphereRansac(pts, o);
        ASSERT_TRUE(f.ok);
        EXPECT_LT((f.sphere.centre - truth.centre).norm(), 0.01) << "fixed radius " << fixed;
        EXPECT_NEAR(f.sphere.radius, 12.5, 0.01);
        EXPECT_GE(f.inliers.size(), 2900u);
        EXPECT_LT(f.inliers.size(), 3100u);
        EXPECT_LT(f.rms, 0.03);
    }
}

TEST(HeadCalibration, RecoversTheDeliberateHeadErrors) {
    for (std::uint64_t seed : {7u, 21u, 1234u}) {
        const test::SimulatedHeads heads = test::simulatedHeads(seed);
        const auto spheres = fiveSpheres();
        const proc::BoardSamples samples = test::scanSpheres(heads, spheres, calibrationScan());
        const proc::CalibrationResult r = proc::calibrateHeads(samples, heads.reported, {spheres});
        ASSERT_TRUE(r.ok());
        for (int h = 0; h < 4; ++h) {
            const auto& hr = r.heads[static_cast<std::size_t>(h)];
            const acq::HeadGeometry before = acq::geometryFromCalibration(hr.reported);
            const acq::HeadGeometry got = acq::geometryFromCalibration(hr.calibrated);
            const double originError = (got.origin - heads.effectiveOrigin(h)).norm();
            const double laserError = degreesBetween(got.laser, heads.truth[h].laser);
            const double lateralError = degreesBetween(got.lateral, heads.truth[h].lateral);
            std::printf("seed %llu head %c: %d spheres, %s start, %d iterations; error before %.3f mm %.4f deg, after %.4f mm, "
                        "laser %.5f deg, lateral %.5f deg; rms %.3f -> %.4f mm\n",
                        static_cast<unsigned long long>(seed), headLetter(hr.head), static_cast<int>(hr.spheres.size()),
                        hr.start.c_str(), hr.iterations, (before.origin - heads.effectiveOrigin(h)).norm(),
                        degreesBetween(before.laser, heads.truth[h].laser), originError, laserError, lateralError,
                        hr.rmsBefore, hr.rmsAfter);
            EXPECT_EQ(hr.spheres.size(), 5u);
            EXPECT_EQ(hr.start, "umeyama");
            EXPECT_LT(originError, 0.02);
            EXPECT_LT(laserError, 0.01);
            EXPECT_LT(lateralError, 0.01);
            EXPECT_LT(hr.rmsAfter, 0.03);  // the noise is 0.02 mm
            for (const auto& s : hr.spheres) EXPECT_LT(s.errorAfter, 0.02);
        }
    }
}

TEST(HeadCalibration, OneSphereCorrectsTheOffsetOnly) {
    const test::SimulatedHeads heads = test::simulatedHeads(5);
    const std::vector<proc::Sphere> one = {{{200, 130, 12.5}, 12.5}};
    test::SphereScan scan = calibrationScan();
    scan.lineY = {130};
    const proc::CalibrationResult r = proc::calibrateHeads(test::scanSpheres(heads, one, scan), heads.reported, {one});
    ASSERT_TRUE(r.ok());
    for (const auto& hr : r.heads) {
        EXPECT_EQ(hr.start, "translation");
        EXPECT_LT(hr.rmsAfter, 0.03);
        EXPECT_LT(hr.spheres.front().errorAfter, 0.02);  // the sphere itself comes out right
    }
}

TEST(HeadCalibration, AHeadThatSeesNoSphereIsReported) {
    const test::SimulatedHeads heads = test::simulatedHeads(5);
    const auto spheres = fiveSpheres();
    proc::BoardSamples samples = test::scanSpheres(heads, spheres, calibrationScan());
    samples[1].s.clear();
    const proc::CalibrationResult r = proc::calibrateHeads(samples, heads.reported, {spheres});
    EXPECT_FALSE(r.ok());
    EXPECT_FALSE(r.heads[1].ok);
    EXPECT_NE(r.heads[1].message.find("none of the calibration spheres"), std::string::npos);
    EXPECT_TRUE(r.heads[0].ok);
    EXPECT_EQ(r.calibrations()[1].offset, heads.reported[1].offset);
}

TEST(HeadCalibration, StoredAndReadBack) {
    const test::SimulatedHeads heads = test::simulatedHeads(9);
    const auto spheres = fiveSpheres();
    const proc::CalibrationResult r = proc::calibrateHeads(test::scanSpheres(heads, spheres, calibrationScan()), heads.reported, {spheres});
    test::ScratchDir dir;
    proc::writeCalibration(dir / "calibration.json", r, {spheres});
    const proc::HeadCalibrations back = proc::readCalibration(dir / "calibration.json");
    for (int h = 0; h < 4; ++h) {
        EXPECT_EQ(back[h].offset, r.heads[h].calibrated.offset);
        EXPECT_EQ(back[h].rotation, r.heads[h].calibrated.rotation);
        EXPECT_EQ(back[h].flags, r.heads[h].calibrated.flags);
    }
    proc::writeCalibrationTarget(dir / "target.json", {spheres});
    const proc::CalibrationTarget t = proc::readCalibrationTarget(dir / "target.json");
    ASSERT_EQ(t.spheres.size(), 5u);
    EXPECT_EQ(t.spheres[1].centre, spheres[1].centre);
    EXPECT_THROW(proc::readCalibration(dir / "target.json"), IoError);
}
