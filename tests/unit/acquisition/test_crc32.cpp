// CRC-32 (acquisition/crc32.h): the standard check values and incremental use.
#include <gtest/gtest.h>

#include <string_view>

#include "acquisition/crc32.h"

using namespace lithoscan::acq;

namespace {
std::uint32_t crcOf(std::string_view s) {
    return crc32(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
}
}  // namespace

TEST(Crc32, KnownVectors) {
    EXPECT_EQ(crcOf(""), 0x00000000u);
    EXPECT_EQ(crcOf("123456789"), 0xCBF43926u);  // the check value of CRC-32/ISO-HDLC
    EXPECT_EQ(crcOf("a"), 0xE8B7BE43u);
    EXPECT_EQ(crcOf("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
    const std::vector<std::uint8_t> zeros(32, 0);
    EXPECT_EQ(crc32(zeros), 0x190A55ADu);
}

TEST(Crc32, IncrementalEqualsWholeAtEverySplit) {
    const std::string_view s = "The quick brown fox jumps over the lazy dog, twice over the lazy dog";
    const auto* p = reinterpret_cast<const std::uint8_t*>(s.data());
    const std::uint32_t whole = crc32(std::span(p, s.size()));
    for (std::size_t cut = 0; cut <= s.size(); ++cut)
        EXPECT_EQ(crc32Update(crc32(std::span(p, cut)), std::span(p + cut, s.size() - cut)), whole) << cut;
}

TEST(Crc32, DetectsEverySingleBitFlip) {
    std::vector<std::uint8_t> b(100);
    for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>(i * 37 + 11);
    const auto good = crc32(b);
    for (std::size_t bit = 0; bit < b.size() * 8; ++bit) {
        b[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
        EXPECT_NE(crc32(b), good);
        b[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    }
}
