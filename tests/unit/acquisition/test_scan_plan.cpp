// The raster (acquisition/scan_plan.h): lines cover the region, serpentine, at legal pitches.
#include <gtest/gtest.h>

#include "acquisition/scan_plan.h"
#include "acquisition/work_frame.h"
#include "base/error.h"

using namespace lithoscan;
using namespace lithoscan::acq;

TEST(ScanPlan, TheWholeBoardAtHalfAMillimetre) {
    const ScanPlan p = planRaster(ScanRegion{});
    ASSERT_EQ(p.lines.size(), 10u);  // 550 mm in steps of 60 mm (64 mm lines, 4 mm overlap)
    EXPECT_EQ(p.pitchUm, 500u);
    EXPECT_EQ(p.lateralStep, 5);
    for (std::size_t j = 0; j < p.lines.size(); ++j) {
        EXPECT_EQ(p.lines[j].yUm, static_cast<std::int32_t>(30000 + 60000 * j));
        EXPECT_EQ(p.lines[j].forward, j % 2 == 0);
    }
    // Lines reach 25 mm past the region in x: a tilted head sees a tall tool off-centre.
    EXPECT_EQ(p.lines[0].kFirst, -50);
    EXPECT_EQ(p.lines[0].kLast, 2150);
    EXPECT_EQ(p.profilesExpected(), 10u * 2201u * 4u);
    // Every y of the board is inside some line (each line spans its y +- 32 mm).
    for (double y = 0; y <= 550; y += 0.5) {
        bool covered = false;
        for (const auto& l : p.lines) covered |= std::abs(y - l.yUm * 1e-3) <= 32.0;
        EXPECT_TRUE(covered) << y;
    }
}

TEST(ScanPlan, ARegionGetsOnlyTheLinesItNeeds) {
    const ScanPlan p = planRaster(ScanRegion{100, 200, 160, 250}, PlanOptions{1.0});
    ASSERT_EQ(p.lines.size(), 1u);
    EXPECT_EQ(p.lines[0].yUm, 230000);
    EXPECT_EQ(p.lines[0].kFirst, 75);
    EXPECT_EQ(p.lines[0].kLast, 185);
    EXPECT_EQ(p.lateralStep, 10);
}

TEST(ScanPlan, RefusesWhatTheHeadsCannotDo) {
    EXPECT_THROW(planRaster(ScanRegion{0, 0, 100, 100}, PlanOptions{0.3}), InvalidArgument);
    EXPECT_THROW(planRaster(ScanRegion{0, 0, 100, 100}, PlanOptions{0.0}), InvalidArgument);
    EXPECT_THROW(planRaster(ScanRegion{100, 0, 100, 100}), InvalidArgument);
    EXPECT_THROW(planRaster(ScanRegion{0, 0, 2000, 100}), InvalidArgument);
    EXPECT_NO_THROW(planRaster(ScanRegion{0, 0, 100, 100}, PlanOptions{0.1}));
    EXPECT_NO_THROW(planRaster(ScanRegion{0, 0, 100, 100}, PlanOptions{6.4}));
}

// The plan against GRBL's travel ($130, $131), the board's corner 40 mm inside its minimum end.
TEST(ScanPlan, TheWholeBoardFitsTheDefaultTravelAndNotASmallerOne) {
    const ScanPlan whole = planRaster(ScanRegion{});
    EXPECT_FALSE(travelProblem(whole, 1130, 630, 40));
    const auto tooSmall = travelProblem(whole, 1000, 630, 40);
    ASSERT_TRUE(tooSmall);
    EXPECT_NE(tooSmall->find("does not fit the gantry's travel"), std::string::npos) << *tooSmall;
    EXPECT_NE(tooSmall->find("$130=1000.0"), std::string::npos) << *tooSmall;
    EXPECT_NE(tooSmall->find("x -40.0..960.0"), std::string::npos) << *tooSmall;
    // A region within the smaller travel fits it.
    EXPECT_FALSE(travelProblem(planRaster(ScanRegion{0, 0, 400, 300}), 600, 400, 40));
    // y counts the lines' carriage positions: a line at y = 390 leaves a travel ending at 360.
    EXPECT_TRUE(travelProblem(planRaster(ScanRegion{0, 0, 400, 420}), 600, 400, 40));
}
