#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "synthetic/random.h"

using lithoscan::synth::deriveSeed;
using lithoscan::synth::Rng;

TEST(SyntheticRandom, SameSeedSameSequence) {
    Rng a(42), b(42), c(43);
    bool differs = false;
    for (int i = 0; i < 1000; ++i) {
        const auto x = a.next();
        EXPECT_EQ(x, b.next());
        differs |= x != c.next();
    }
    EXPECT_TRUE(differs);
}

// Pinned values: a change here changes every synthetic tool and breaks scene files on disk.
TEST(SyntheticRandom, SequenceIsPinned) {
    Rng rng(1);
    const std::uint64_t first = rng.next();
    const std::uint64_t second = rng.next();
    Rng again(1);
    EXPECT_EQ(again.next(), first);
    EXPECT_EQ(first, 0xb3f2af6d0fc710c5ULL);
    EXPECT_EQ(second, 0x853b559647364ceaULL);
}

TEST(SyntheticRandom, UniformIsInUnitIntervalWithRightMoments) {
    Rng rng(7);
    double sum = 0.0, sum2 = 0.0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double u = rng.uniform();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum += u;
        sum2 += u * u;
    }
    EXPECT_NEAR(sum / n, 0.5, 0.005);
    EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12.0, 0.002);
    for (int i = 0; i < 1000; ++i) {
        const double x = rng.uniform(-3.0, 5.0);
        ASSERT_GE(x, -3.0);
        ASSERT_LT(x, 5.0);
    }
}

TEST(SyntheticRandom, BelowIsUnbiasedAndInRange) {
    Rng rng(9);
    std::vector<int> histogram(7, 0);
    const int n = 70000;
    for (int i = 0; i < n; ++i) {
        const auto k = rng.below(7);
        ASSERT_LT(k, 7u);
        ++histogram[k];
    }
    for (int h : histogram) EXPECT_NEAR(h, n / 7, 400);
    for (int i = 0; i < 1000; ++i) {
        const int v = rng.between(-2, 2);
        ASSERT_GE(v, -2);
        ASSERT_LE(v, 2);
    }
    EXPECT_EQ(rng.below(1), 0u);
}

TEST(SyntheticRandom, NormalHasUnitVariance) {
    Rng rng(11);
    double sum = 0.0, sum2 = 0.0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double x = rng.normal();
        sum += x;
        sum2 += x * x;
    }
    EXPECT_NEAR(sum / n, 0.0, 0.01);
    EXPECT_NEAR(sum2 / n, 1.0, 0.01);
    double s = 0.0;
    for (int i = 0; i < 1000; ++i) s += rng.normal(10.0, 0.5);
    EXPECT_NEAR(s / 1000, 10.0, 0.1);
}

TEST(SyntheticRandom, DerivedSeedsAreDistinctStreams) {
    std::set<std::uint64_t> seen;
    for (std::uint64_t stream = 0; stream < 1000; ++stream) seen.insert(deriveSeed(5, stream));
    EXPECT_EQ(seen.size(), 1000u);
    EXPECT_EQ(deriveSeed(5, 3), deriveSeed(5, 3));
    EXPECT_NE(deriveSeed(5, 3), deriveSeed(6, 3));
}
