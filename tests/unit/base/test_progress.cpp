#include "base/progress.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace lithoscan;

TEST(Progress, DefaultReportsNowhereAndNeverStops) {
    const Progress p;
    p.report(0.5, "x");
    EXPECT_FALSE(p.cancelled());
    EXPECT_NO_THROW(p.throwIfCancelled());
}

TEST(Progress, SubRangeMapsFractions) {
    std::vector<double> seen;
    std::string stage;
    const Progress p([&](double f, std::string_view s) { seen.push_back(f); stage = s; });
    const Progress sub = p.sub(0.5, 0.75);
    sub.report(0.0, "normals");
    sub.report(1.0, "normals");
    ASSERT_EQ(seen.size(), 2u);
    EXPECT_DOUBLE_EQ(seen[0], 0.5);
    EXPECT_DOUBLE_EQ(seen[1], 0.75);
    EXPECT_EQ(stage, "normals");
}

TEST(Progress, StopRequestCancels) {
    std::stop_source source;
    const Progress p({}, source.get_token());
    const Progress sub = p.sub(0.0, 0.5);
    EXPECT_FALSE(sub.cancelled());
    source.request_stop();
    EXPECT_TRUE(p.cancelled());
    EXPECT_TRUE(sub.cancelled());
    EXPECT_THROW(sub.throwIfCancelled(), Cancelled);
}
