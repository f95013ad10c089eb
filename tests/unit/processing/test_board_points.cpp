// Profiles to points (core/processing/board_points.h): a session folder written by hand, with
// one head's profiles of a flat board on two neighbouring scan lines that overlap by 4 mm, as
// the scan plan lays them (scan_plan.h: 64 mm lines 60 mm apart).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "acquisition/head_model.h"
#include "acquisition/journal.h"
#include "processing/board_points.h"
#include "test_support.h"

using namespace lithoscan;

namespace {

// One profile per line at x = 100 mm, every sample returning the board plane's range.
void writeTwoLineSession(const std::filesystem::path& dir, double lineStep) {
    std::ofstream(dir / "session.json") << nlohmann::json{{"format", "lithoscan-scan-session"}, {"pitch_mm", 0.5}, {"lateral_step", 5}}.dump();
    acq::JournalWriter journal(dir / "journal.lsj", true);
    acq::HelloReply hello;
    hello.deviceId = "TEST";
    hello.firmware = "test";
    for (int h = 0; h < kHeadCount; ++h) hello.heads.push_back(acq::nominalCalibration(headFromIndex(h)));
    std::string hex;
    for (auto b : hello.encode()) {
        char s[3];
        std::snprintf(s, sizeof s, "%02x", b);
        hex += s;
    }
    const std::string header = nlohmann::json{{"hello_hex", hex}}.dump();
    journal.append(acq::JournalRecord::Header, std::span(reinterpret_cast<const std::uint8_t*>(header.data()), header.size()));
    const acq::HeadGeometry g = acq::nominalHeadGeometry(Head::A);
    const double range = -g.origin.z() / g.laser.z();  // along the laser down to z = 0
    for (std::uint32_t line = 0; line < 2; ++line) {
        acq::ProfileMessage p;
        p.head = 0;
        p.total = 128;  // 640 native samples, every fifth
        p.encoderXUm = 100000;
        p.encoderYUm = static_cast<std::int32_t>(std::lround((100.0 + line * lineStep) * 1000));
        p.ranges.assign(128, static_cast<std::uint16_t>(std::lround(range / acq::kRangeUnit)));
        std::vector<std::uint8_t> payload(4);
        std::memcpy(payload.data(), &line, 4);
        const auto body = p.encode();
        payload.insert(payload.end(), body.begin(), body.end());
        journal.append(acq::JournalRecord::Profile, payload);
    }
}

std::vector<float> sortedY(const PointCloud& c) {
    std::vector<float> y;
    for (std::size_t i = 0; i < c.size(); ++i) y.push_back(c.position(i).y());
    std::sort(y.begin(), y.end());
    return y;
}

}  // namespace

TEST(BoardPoints, TheStripTwoLinesShareIsKeptOnce) {
    test::ScratchDir dir;
    writeTwoLineSession(dir.path(), 60.0);
    proc::SessionInfo info;
    const PointCloud c = proc::sessionBoardPoints(dir.path(), {}, &info);
    ASSERT_EQ(info.lineY.size(), 2u);
    EXPECT_NEAR(info.lineY.at(1) - info.lineY.at(0), 60.0, 1e-9);
    const auto y = sortedY(c);
    // 2 x 128 samples at 0.5 mm cover 60 + 63.5 mm; the 4 mm they share once: 248 points, evenly spaced.
    EXPECT_EQ(y.size(), 248u);
    for (std::size_t i = 1; i < y.size(); ++i) {
        EXPECT_GT(y[i] - y[i - 1], 0.45f) << "two points " << y[i] - y[i - 1] << " mm apart at y = " << y[i];
        EXPECT_LT(y[i] - y[i - 1], 0.55f) << "a gap at y = " << y[i];
    }
}

TEST(BoardPoints, LinesThatDoNotOverlapKeepEverySample) {
    test::ScratchDir dir;
    writeTwoLineSession(dir.path(), 70.0);
    const PointCloud c = proc::sessionBoardPoints(dir.path());
    EXPECT_EQ(c.size(), 256u);
}
