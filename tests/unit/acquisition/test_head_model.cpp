// Head geometry (acquisition/head_model.h) against docs/protocol.md section 6.
#include <gtest/gtest.h>

#include "acquisition/head_model.h"

using namespace lithoscan;
using namespace lithoscan::acq;

TEST(HeadModel, NominalLasersMeetTheGlassUnderTheCarriage) {
    for (int h = 0; h < 4; ++h) {
        const auto g = nominalHeadGeometry(headFromIndex(h));
        const Eigen::Vector3d hit = g.origin + kHeadStandoff * g.laser;
        EXPECT_NEAR(hit.norm(), 0.0, 1e-9) << h;
        EXPECT_NEAR((-g.laser.cast<float>() - headViewDirection(headFromIndex(h))).norm(), 0.0f, 1e-6f) << h;
        EXPECT_NEAR(std::acos(g.laser.dot(-g.camera)) * 180 / 3.14159265358979, kCameraAngleDegrees, 1e-6) << h;
        EXPECT_EQ(g.origin.z() > 0, h < 2);  // A, B above; C, D below the glass
    }
}

TEST(HeadModel, CalibrationRecordsDescribeTheGeometry) {
    for (int h = 0; h < 4; ++h) {
        const auto c = nominalCalibration(headFromIndex(h));
        EXPECT_EQ(c.underGlass(), h >= 2);
        const auto g = geometryFromCalibration(c);
        const auto n = nominalHeadGeometry(headFromIndex(h));
        EXPECT_NEAR((g.origin - n.origin).norm(), 0, 1e-5);
        EXPECT_NEAR((g.laser - n.laser).norm(), 0, 1e-12);
    }
    auto c = nominalCalibration(Head::A);
    c.rotation = {0, 0, 0.01f};  // 10 mrad about z turns the line in the board plane
    const auto g = geometryFromCalibration(c);
    EXPECT_NEAR(g.lateral.x(), -std::sin(0.01), 1e-6);
    EXPECT_NEAR(g.laser.norm(), 1.0, 1e-12);
}

TEST(HeadModel, ProfilesBecomePointsAtTheirSamples) {
    ProfileMessage p;
    p.head = 0;
    p.total = 5;
    p.first = 1;
    p.ranges = {10000, 0, 10000};  // samples 1 and 3 at 100 mm; sample 2 no return
    p.encoderXUm = 200000;
    p.encoderYUm = 300000;
    PointCloud cloud;
    cloud.enableHeads();
    profileToPoints(p, nominalHeadGeometry(Head::A), 0.5, cloud);
    ASSERT_EQ(cloud.size(), 2u);
    EXPECT_NEAR(cloud.position(0).x(), 200.0f, 1e-4f);
    EXPECT_NEAR(cloud.position(0).y(), 299.5f, 1e-4f);
    EXPECT_NEAR(cloud.position(0).z(), 0.0f, 1e-4f);
    EXPECT_NEAR(cloud.position(1).y(), 300.5f, 1e-4f);
    EXPECT_EQ(cloud.head(1), Head::A);
}
