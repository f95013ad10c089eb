#include "base/error.h"

#include <gtest/gtest.h>

using namespace lithoscan;

TEST(IoError, NamesFileAndLine) {
    const IoError e("scan.xyz", FileLocation::atLine(12), "expected 3 or 6 numbers, found 4");
    EXPECT_STREQ(e.what(), "scan.xyz:12: expected 3 or 6 numbers, found 4");
    EXPECT_EQ(*e.where().line, 12u);
    EXPECT_EQ(e.file(), "scan.xyz");
}

TEST(IoError, NamesFileAndByteOffset) {
    const IoError e("tool.ply", FileLocation::atByte(4096), "file ends inside vertex 17");
    EXPECT_STREQ(e.what(), "tool.ply: byte 4096: file ends inside vertex 17");
}

TEST(IoError, WithoutLocation) {
    const IoError e("missing.stl", "cannot open: No such file or directory");
    EXPECT_STREQ(e.what(), "missing.stl: cannot open: No such file or directory");
    EXPECT_FALSE(e.where().line.has_value());
    EXPECT_FALSE(e.where().byteOffset.has_value());
}

TEST(Errors, DeriveFromOneRoot) {
    EXPECT_THROW(throw IoError("a", "b"), Error);
    EXPECT_THROW(throw InvalidArgument("k must be positive"), Error);
    EXPECT_THROW(throw Cancelled(), Error);
}
