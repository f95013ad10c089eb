// The shared scanner of the text formats: lines, tokens and number parsing.
#include <gtest/gtest.h>

#include "io/text_scanner.h"

namespace lithoscan::test {
namespace {

using io::parseFloat;
using io::parseInteger;

TEST(TextScanner, SplitsLinesOfEveryEndingAndCountsThem) {
    const std::filesystem::path file = "t.txt";
    io::TextScanner scan("a\r\nb\n\nlast", file);
    std::string_view line;
    ASSERT_TRUE(scan.nextLine(line));
    EXPECT_EQ(line, "a");
    ASSERT_TRUE(scan.nextLine(line));
    EXPECT_EQ(line, "b");
    ASSERT_TRUE(scan.nextLine(line));
    EXPECT_EQ(line, "");
    ASSERT_TRUE(scan.nextLine(line));
    EXPECT_EQ(line, "last");
    EXPECT_EQ(scan.lineNumber(), 4u);
    EXPECT_FALSE(scan.nextLine(line));
    try {
        scan.fail("boom");
        FAIL();
    } catch (const IoError& e) {
        EXPECT_STREQ(e.what(), "t.txt:4: boom");
    }
}

TEST(TextScanner, TokensAreSeparatedByBlanks) {
    io::Tokenizer t(" \tone  two\tthree \r");
    std::string_view tok;
    ASSERT_TRUE(t.next(tok));
    EXPECT_EQ(tok, "one");
    ASSERT_TRUE(t.next(tok));
    EXPECT_EQ(tok, "two");
    EXPECT_EQ(t.rest(), "three \r");
    ASSERT_TRUE(t.next(tok));
    EXPECT_TRUE(t.atEnd());
    EXPECT_FALSE(t.next(tok));
}

TEST(TextScanner, ParsesFloatsExactlyAndRefusesJunk) {
    float f = 0;
    EXPECT_TRUE(parseFloat("0.1", f));
    EXPECT_EQ(f, 0.1f);
    EXPECT_TRUE(parseFloat("+2.5e-3", f));
    EXPECT_EQ(f, 2.5e-3f);
    EXPECT_TRUE(parseFloat("-.5", f));
    EXPECT_EQ(f, -0.5f);
    EXPECT_TRUE(parseFloat("1e-50", f));  // underflow is zero
    EXPECT_EQ(f, 0.f);
    EXPECT_TRUE(parseFloat("1.17549435e-38", f));
    EXPECT_FALSE(parseFloat("1e39", f));  // overflow is refused
    EXPECT_FALSE(parseFloat("1.5x", f));
    EXPECT_FALSE(parseFloat("", f));
    EXPECT_FALSE(parseFloat("+", f));
    EXPECT_FALSE(parseFloat("+-1", f));
    EXPECT_FALSE(parseFloat("0x10", f));
    EXPECT_FALSE(parseFloat("1,5", f));  // no locale decimal commas
    double d = 0;
    EXPECT_TRUE(parseFloat("0.1", d));
    EXPECT_EQ(d, 0.1);
}

TEST(TextScanner, ParsesIntegers) {
    std::int64_t v = 0;
    EXPECT_TRUE(parseInteger("-42", v));
    EXPECT_EQ(v, -42);
    EXPECT_TRUE(parseInteger("+7", v));
    EXPECT_EQ(v, 7);
    EXPECT_FALSE(parseInteger("3.0", v));
    EXPECT_FALSE(parseInteger("99999999999999999999", v));
    EXPECT_FALSE(parseInteger("", v));
}

TEST(TextScanner, QuotesTokensSafelyForMessages) {
    EXPECT_EQ(io::quoteToken("abc"), "'abc'");
    EXPECT_EQ(io::quoteToken(std::string_view("a\0b", 3)), "'a\\x00b'");
    EXPECT_EQ(io::quoteToken(std::string(100, 'x')), "'" + std::string(40, 'x') + "...'");
}

}  // namespace
}  // namespace lithoscan::test
