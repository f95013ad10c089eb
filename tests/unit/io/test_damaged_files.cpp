// Damage common to every format: a file cut at any byte, or with random bytes overwritten, is
// an IoError or (where the format cannot tell) a mesh whose indices are all valid; never a
// crash, a hang, or a silently shortened result where the format's counts allow to tell.
#include <random>

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

struct Damageable {
    const char* name;      // file name, giving the format
    Encoding encoding;
    bool countsTellCuts;   // a cut anywhere before the last line is detectable
};
// Readable test names in ctest: the value printed is what the case checks.
inline void PrintTo(const Damageable& c, std::ostream* os) { *os << c.name; }

class DamagedFiles : public ::testing::TestWithParam<Damageable> {};

void expectValidIfRead(const std::filesystem::path& path) {
    try {
        const IndexedMesh m = readMesh(path);
        for (const Triangle& t : m.triangles) {
            for (std::uint32_t i : t) ASSERT_LT(i, m.vertices.size());
        }
        ASSERT_TRUE(m.faceLabels.empty() || m.faceLabels.size() == m.triangles.size());
    } catch (const IoError&) {
    }
}

TEST_P(DamagedFiles, CutAtAnyByte) {
    const Damageable& d = GetParam();
    ScratchDir dir;
    WriteOptions o;
    o.encoding = d.encoding;
    o.syncToDisk = false;
    const IndexedMesh mesh = sampleMesh(4);
    if (std::string(d.name).ends_with(".pcd") || std::string(d.name).ends_with(".xyz")) writePointCloud(dir / d.name, mesh.vertices, o);
    else writeMesh(dir / d.name, mesh, o);
    const std::string bytes = readFile(dir / d.name);
    const std::size_t lastLine = d.encoding == Encoding::Ascii ? bytes.size() - 1 - bytes.rfind('\n', bytes.size() - 2) : 0;
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        // A fresh name each time: rewriting one file in place makes ext4 flush it (auto_da_alloc).
        const auto cut = dir / ("cut" + std::to_string(n) + std::filesystem::path(d.name).extension().string());
        writeFile(cut, bytes.substr(0, n));
        if (d.countsTellCuts && n < bytes.size() - lastLine) {
            EXPECT_THROW((void)readMesh(cut), IoError) << d.name << " cut at " << n << " of " << bytes.size();
        } else {
            expectValidIfRead(cut);
        }
        std::filesystem::remove(cut);
    }
}

TEST_P(DamagedFiles, RandomBytesOverwritten) {
    const Damageable& d = GetParam();
    ScratchDir dir;
    WriteOptions o;
    o.encoding = d.encoding;
    o.syncToDisk = false;
    writeMesh(dir / d.name, sampleMesh(4), o);
    const std::string bytes = readFile(dir / d.name);
    std::mt19937 rng(99);
    const auto bad = dir / (std::string("bad") + std::filesystem::path(d.name).extension().string());
    for (int trial = 0; trial < 400; ++trial) {
        std::string damaged = bytes;
        for (int k = 0; k <= trial % 4; ++k) damaged[rng() % damaged.size()] = static_cast<char>(rng());
        writeFile(bad, damaged);
        expectValidIfRead(bad);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Formats, DamagedFiles,
    ::testing::Values(Damageable{"m.ply", Encoding::Binary, true}, Damageable{"a.ply", Encoding::Ascii, true},
                      Damageable{"m.stl", Encoding::Binary, true}, Damageable{"a.stl", Encoding::Ascii, true},
                      Damageable{"m.off", Encoding::Ascii, true}, Damageable{"m.pcd", Encoding::Binary, true},
                      Damageable{"a.pcd", Encoding::Ascii, true}, Damageable{"m.om", Encoding::Binary, true},
                      Damageable{"m.obj", Encoding::Ascii, false}, Damageable{"m.xyz", Encoding::Ascii, false}),
    [](const auto& param) {
        std::string n = param.param.name;
        for (char& c : n) c = c == '.' ? '_' : c;
        return n;
    });

}  // namespace
}  // namespace lithoscan::test
