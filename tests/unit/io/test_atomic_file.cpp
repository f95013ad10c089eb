// Writes replace the target only when complete; failures leave it untouched and no litter.
#include <csignal>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

std::size_t entries(const std::filesystem::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
    return n;
}

TEST(AtomicFile, CommitReplacesTheTarget) {
    ScratchDir dir;
    writeFile(dir / "t.bin", "old content");
    {
        io::AtomicFileWriter w(dir / "t.bin");
        w.write("new ");
        EXPECT_EQ(readFile(dir / "t.bin"), "old content");  // not yet
        EXPECT_EQ(entries(dir.path()), 2u);                  // the target and the temporary file
        const std::string big(3 * io::AtomicFileWriter::kBufferSize, 'x');
        w.write(big.data(), big.size());
        w.commit();
        EXPECT_EQ(w.bytesWritten(), 4 + big.size());
    }
    EXPECT_EQ(readFile(dir / "t.bin").size(), 4 + 3 * io::AtomicFileWriter::kBufferSize);
    EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, WithoutCommitTheTargetStaysAndTheTemporaryGoes) {
    ScratchDir dir;
    writeFile(dir / "t.bin", "old content");
    {
        io::AtomicFileWriter w(dir / "t.bin");
        w.write("half written");
    }
    EXPECT_EQ(readFile(dir / "t.bin"), "old content");
    EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, AFailingSerializerLeavesTheOldMesh) {
    ScratchDir dir;
    writeMesh(dir / "m.ply", sampleMesh(3));
    const std::string before = readFile(dir / "m.ply");
    IndexedMesh bad = sampleMesh(5);
    bad.triangles[3][1] = 1000;
    EXPECT_THROW(writeMesh(dir / "m.ply", bad), InvalidArgument);
    EXPECT_EQ(readFile(dir / "m.ply"), before);
    EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, MissingFolderIsAnIoErrorNamingTheTarget) {
    ScratchDir dir;
    const auto target = dir / "no/such/folder/m.ply";
    const IoError e = expectIoError([&] { writeMesh(target, sampleMesh(3)); });
    EXPECT_EQ(e.file(), target);
    EXPECT_TRUE(mentions(e, "No such file or directory"));
}

TEST(AtomicFile, FolderRefusingNewFilesIsAnIoError) {
    // /proc refuses new files even to root.
    const IoError e = expectIoError([] { writePointCloud("/proc/lithoscan-test.xyz", sampleMesh(2).vertices); });
    EXPECT_TRUE(mentions(e, "cannot create a file in /proc"));
    EXPECT_EQ(e.file(), "/proc/lithoscan-test.xyz");
}

TEST(AtomicFile, ReadOnlyFolderIsAnIoError) {
    if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders";
    ScratchDir dir;
    std::filesystem::create_directory(dir / "ro");
    ::chmod((dir / "ro").c_str(), 0555);
    EXPECT_TRUE(mentions(expectIoError([&] { writeMesh(dir / "ro/m.ply", sampleMesh(2)); }), "Permission denied"));
}

TEST(AtomicFile, DiskFullIsAnIoError) {
    // /dev/full is a device: it is written in place, and every write fails with ENOSPC. A link
    // with a mesh extension lets the public functions reach it.
    ScratchDir dir;
    std::filesystem::create_symlink("/dev/full", dir / "full.ply");
    const IoError e = expectIoError([&] { writeMesh(dir / "full.ply", sampleMesh(4)); });
    EXPECT_TRUE(mentions(e, "No space left on device"));
    EXPECT_EQ(e.file(), dir / "full.ply");
    const IoError direct = expectIoError([] {
        io::AtomicFileWriter w("/dev/full");
        const std::string data(io::AtomicFileWriter::kBufferSize + 10, 'x');
        w.write(data.data(), data.size());
        w.commit();
    });
    EXPECT_TRUE(mentions(direct, "No space left on device"));
}

// A limit on the file size makes the write fail half way, like a full disk would.
TEST(AtomicFile, AWriteFailingHalfWayLeavesTheTargetUntouched) {
    ScratchDir dir;
    writeMesh(dir / "m.ply", sampleMesh(3));
    const std::string before = readFile(dir / "m.ply");
    struct rlimit old {};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
    auto* previous = std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit small = old;
    small.rlim_cur = 64 * 1024;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    const IoError e = expectIoError([&] { writeMesh(dir / "m.ply", sampleMesh(200)); });
    ::setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, previous);
    EXPECT_TRUE(mentions(e, "cannot write"));
    EXPECT_TRUE(mentions(e, "File too large"));
    EXPECT_EQ(readFile(dir / "m.ply"), before);
    EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, KeepsThePermissionsOfTheFileItReplaces) {
    ScratchDir dir;
    writeFile(dir / "m.xyz", "1 2 3\n");
    ::chmod((dir / "m.xyz").c_str(), 0640);
    writePointCloud(dir / "m.xyz", sampleMesh(2).vertices);
    struct stat st {};
    ASSERT_EQ(::stat((dir / "m.xyz").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0640u);
}

TEST(AtomicFile, WritingThroughASymlinkReplacesItsTarget) {
    ScratchDir dir;
    writeFile(dir / "real.xyz", "1 2 3\n");
    std::filesystem::create_symlink(dir / "real.xyz", dir / "link.xyz");
    writePointCloud(dir / "link.xyz", sampleMesh(2).vertices);
    EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.xyz"));
    EXPECT_EQ(readPointCloud(dir / "real.xyz").size(), 4u);
}

TEST(AtomicFile, ANameNearTheLengthLimitStillWrites) {
    ScratchDir dir;
    const std::string name = std::string(250, 'n') + ".xyz";  // 254 bytes, the temporary name is shortened
    writePointCloud(dir / name, sampleMesh(2).vertices);
    EXPECT_EQ(readPointCloud(dir / name).size(), 4u);
    EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, ADirectoryAsTargetIsRefused) {
    ScratchDir dir;
    std::filesystem::create_directory(dir / "d.ply");
    EXPECT_TRUE(mentions(expectIoError([&] { writeMesh(dir / "d.ply", sampleMesh(2)); }), "is a directory"));
}

}  // namespace
}  // namespace lithoscan::test
