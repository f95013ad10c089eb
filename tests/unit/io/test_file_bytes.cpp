// Reading whole files: regular files of any size, pipes, and the errors on the way.
#include <thread>

#include <sys/stat.h>

#include <gtest/gtest.h>

#include "io/file_bytes.h"
#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

TEST(FileBytes, ReadsEveryByte) {
    ScratchDir dir;
    std::string content(5'000'003, '\0');
    for (std::size_t i = 0; i < content.size(); ++i) content[i] = static_cast<char>(i * 31 + 7);
    writeFile(dir / "f.bin", content);
    const io::FileBytes bytes = io::readWholeFile(dir / "f.bin");
    EXPECT_EQ(bytes.view(), content);
    writeFile(dir / "empty", "");
    EXPECT_EQ(io::readWholeFile(dir / "empty").size(), 0u);
}

TEST(FileBytes, ReadsAPipeToItsEnd) {
    ScratchDir dir;
    const auto fifo = dir / "pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string content(300'000, 'p');
    std::thread writer([&] { writeFile(fifo, content); });
    const io::FileBytes bytes = io::readWholeFile(fifo);
    writer.join();
    EXPECT_EQ(bytes.view(), content);
}

TEST(FileBytes, ErrorsNameTheFile) {
    ScratchDir dir;
    IoError e = expectIoError([&] { (void)io::readWholeFile(dir / "missing"); });
    EXPECT_EQ(e.file(), dir / "missing");
    EXPECT_TRUE(mentions(e, "cannot open for reading: No such file or directory"));
    e = expectIoError([&] { (void)io::readWholeFile(dir.path()); });
    EXPECT_TRUE(mentions(e, "is a directory"));
}

}  // namespace
}  // namespace lithoscan::test
