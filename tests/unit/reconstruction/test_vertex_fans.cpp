// VertexFans behaves like a vector of faces per vertex, in place and once a fan outgrows its
// seven places.
#include "reconstruction/vertex_fans.h"

#include <gtest/gtest.h>

using namespace lithoscan;
using namespace lithoscan::recon;

namespace {
std::vector<std::uint32_t> fanOf(const VertexFans& f, std::size_t v) { return {f[v].begin(), f[v].end()}; }
}  // namespace

TEST(VertexFans, KeepsOrderInPlaceAndSpilled) {
    VertexFans fans(3);
    std::vector<std::uint32_t> expected;
    for (std::uint32_t f = 0; f < 12; ++f) {  // the eighth face moves the fan out of place
        fans.push(1, 100 + f);
        expected.push_back(100 + f);
        EXPECT_EQ(fanOf(fans, 1), expected) << "after " << f + 1 << " faces";
    }
    EXPECT_TRUE(fans.empty(0));
    EXPECT_TRUE(fans.empty(2));
    fans.push(2, 7);
    EXPECT_EQ(fanOf(fans, 2), std::vector<std::uint32_t>{7});
    EXPECT_EQ(fanOf(fans, 1), expected);  // another vertex's push leaves the spilled fan alone
}

TEST(VertexFans, EraseTruncatePopAndRewrite) {
    VertexFans fans(2);
    for (std::uint32_t f : {5u, 6u, 7u, 8u}) fans.push(0, f);
    for (std::uint32_t f = 0; f < 10; ++f) fans.push(1, f);
    for (std::size_t v : {std::size_t{0}, std::size_t{1}}) {
        const std::vector<std::uint32_t> before = fanOf(fans, v);
        fans.erase(v, before[1]);
        std::vector<std::uint32_t> expected = before;
        expected.erase(expected.begin() + 1);
        EXPECT_EQ(fanOf(fans, v), expected);
        fans.erase(v, 999);  // not there: nothing changes
        EXPECT_EQ(fanOf(fans, v), expected);
        fans.pop(v);
        expected.pop_back();
        EXPECT_EQ(fanOf(fans, v), expected);
        // Rename in place and keep the first two, as removeFaces does.
        const auto fan = fans.mutableFan(v);
        for (std::uint32_t& f : fan) f += 1000;
        fans.truncate(v, 2);
        EXPECT_EQ(fanOf(fans, v), (std::vector<std::uint32_t>{expected[0] + 1000, expected[1] + 1000}));
        fans.push(v, 42);
        EXPECT_EQ(fanOf(fans, v).back(), 42u);
        EXPECT_EQ(fans[v].size(), 3u);
    }
}
