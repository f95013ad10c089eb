// Formats by file extension.
#include <gtest/gtest.h>

#include "io_test_util.h"

namespace lithoscan::test {
namespace {

TEST(Format, ExtensionsAreCaseInsensitive) {
    EXPECT_EQ(formatFromPath("a/b/scan.PLY"), FileFormat::Ply);
    EXPECT_EQ(formatFromPath("x.Xyz"), FileFormat::Xyz);
    EXPECT_EQ(formatFromPath("x.txt"), FileFormat::Xyz);
    EXPECT_EQ(formatFromPath("x.CSV"), FileFormat::Xyz);
    EXPECT_EQ(formatFromPath("x.off"), FileFormat::Off);
    EXPECT_EQ(formatFromPath("x.obj"), FileFormat::Obj);
    EXPECT_EQ(formatFromPath("x.stl"), FileFormat::Stl);
    EXPECT_EQ(formatFromPath("x.pcd"), FileFormat::Pcd);
    EXPECT_EQ(formatFromPath("archive.v2.om"), FileFormat::Om);
    EXPECT_EQ(formatFromExtension("ply"), FileFormat::Ply);
    EXPECT_EQ(formatFromExtension(".STL"), FileFormat::Stl);
    EXPECT_FALSE(formatFromExtension(".plyx").has_value());
    EXPECT_FALSE(formatFromExtension("").has_value());
}

TEST(Format, UnknownExtensionNamesTheFileAndTheKnownOnes) {
    IoError e = expectIoError([] { (void)formatFromPath("scan.las"); });
    EXPECT_EQ(e.file(), "scan.las");
    EXPECT_TRUE(mentions(e, "unknown file extension '.las'"));
    EXPECT_TRUE(mentions(e, ".ply"));
    EXPECT_TRUE(mentions(e, ".pcd"));
    e = expectIoError([] { (void)formatFromPath("README"); });
    EXPECT_TRUE(mentions(e, "no extension"));
}

TEST(Format, NamesExtensionsAndFaces) {
    EXPECT_STREQ(formatName(FileFormat::Pcd), "PCD");
    EXPECT_EQ(formatExtensions(FileFormat::Xyz).size(), 3u);
    for (FileFormat f : {FileFormat::Ply, FileFormat::Off, FileFormat::Obj, FileFormat::Stl, FileFormat::Om}) {
        EXPECT_TRUE(formatHoldsFaces(f)) << formatName(f);
    }
    EXPECT_FALSE(formatHoldsFaces(FileFormat::Xyz));
    EXPECT_FALSE(formatHoldsFaces(FileFormat::Pcd));
    for (FileFormat f : {FileFormat::Ply, FileFormat::Xyz, FileFormat::Off, FileFormat::Obj, FileFormat::Stl, FileFormat::Pcd,
                         FileFormat::Om}) {
        for (std::string_view ext : formatExtensions(f)) EXPECT_EQ(formatFromExtension(ext), f) << ext;
    }
}

}  // namespace
}  // namespace lithoscan::test
