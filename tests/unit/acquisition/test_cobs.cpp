// COBS (acquisition/cobs.h): the published examples, zero runs, 254-byte blocks, garbage.
#include <gtest/gtest.h>

#include <random>

#include "acquisition/cobs.h"

using namespace lithoscan::acq;
using Bytes = std::vector<std::uint8_t>;

namespace {
Bytes enc(const Bytes& b) { return cobsEncode(b); }
}  // namespace

TEST(Cobs, PublishedExamples) {
    // The examples of Cheshire and Baker's paper as listed on Wikipedia's COBS page.
    EXPECT_EQ(enc({}), (Bytes{0x01}));
    EXPECT_EQ(enc({0x00}), (Bytes{0x01, 0x01}));
    EXPECT_EQ(enc({0x00, 0x00}), (Bytes{0x01, 0x01, 0x01}));
    EXPECT_EQ(enc({0x00, 0x11, 0x00}), (Bytes{0x01, 0x02, 0x11, 0x01}));
    EXPECT_EQ(enc({0x11, 0x22, 0x00, 0x33}), (Bytes{0x03, 0x11, 0x22, 0x02, 0x33}));
    EXPECT_EQ(enc({0x11, 0x22, 0x33, 0x44}), (Bytes{0x05, 0x11, 0x22, 0x33, 0x44}));
    EXPECT_EQ(enc({0x11, 0x00, 0x00, 0x00}), (Bytes{0x02, 0x11, 0x01, 0x01, 0x01}));
}

TEST(Cobs, FullBlocksOf254NonZeroBytes) {
    Bytes b254(254), b255(255);
    for (int i = 0; i < 254; ++i) b254[i] = static_cast<std::uint8_t>(i + 1);
    for (int i = 0; i < 255; ++i) b255[i] = static_cast<std::uint8_t>(i % 255 + 1);
    const Bytes e254 = enc(b254);
    ASSERT_EQ(e254.size(), 256u);
    EXPECT_EQ(e254.front(), 0xFF);
    EXPECT_EQ(e254.back(), 0x01);  // the empty block after a full one
    const Bytes e255 = enc(b255);
    ASSERT_EQ(e255.size(), 257u);
    EXPECT_EQ(e255[0], 0xFF);
    EXPECT_EQ(e255[255], 0x02);
    EXPECT_EQ(cobsDecode(e254).value(), b254);
    EXPECT_EQ(cobsDecode(e255).value(), b255);
    // 254 non-zero bytes then a zero: the zero starts a new block.
    Bytes b = b254;
    b.push_back(0);
    EXPECT_EQ(cobsDecode(enc(b)).value(), b);
}

TEST(Cobs, RoundTripsRandomDataWithoutZerosAndWithinBound) {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 500; ++trial) {
        Bytes b(rng() % 2000);
        const int zeroOdds = trial % 4 == 0 ? 1 : (trial % 4 == 1 ? 300 : 3);  // all-zero-ish .. rare
        for (auto& x : b) x = (rng() % zeroOdds == 0) ? 0 : static_cast<std::uint8_t>(rng() % 255 + 1);
        const Bytes e = enc(b);
        EXPECT_LE(e.size(), cobsMaxEncodedSize(b.size()));
        for (auto x : e) ASSERT_NE(x, 0);
        auto d = cobsDecode(e);
        ASSERT_TRUE(d.has_value());
        EXPECT_EQ(*d, b);
    }
}

TEST(Cobs, RejectsInvalidEncodings) {
    EXPECT_FALSE(cobsDecode(Bytes{0x00}).has_value());              // a zero inside
    EXPECT_FALSE(cobsDecode(Bytes{0x03, 0x11, 0x00}).has_value());  // zero inside a block
    EXPECT_FALSE(cobsDecode(Bytes{0x05, 0x11, 0x22}).has_value());  // code past the end
    EXPECT_FALSE(cobsDecode(Bytes{0x02, 0x11, 0x04}).has_value());
    EXPECT_TRUE(cobsDecode(Bytes{}).has_value());                    // empty decodes to empty
}
