// The scan journal (acquisition/journal.h): records come back as written; a torn or damaged
// tail, as a crash or power cut leaves it, is dropped and truncated before appending.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "acquisition/journal.h"
#include "base/error.h"
#include "test_support.h"

using namespace lithoscan;
using namespace lithoscan::acq;

namespace {

std::vector<std::uint8_t> bytes(std::size_t n, std::uint8_t seed) {
    std::vector<std::uint8_t> b(n);
    for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<std::uint8_t>(seed + i * 7);
    return b;
}

void writeSome(const std::filesystem::path& p, int n) {
    JournalWriter w(p, true);
    for (int i = 0; i < n; ++i) w.append(JournalRecord::Profile, bytes(40 + i, static_cast<std::uint8_t>(i)));
}

}  // namespace

TEST(Journal, RecordsComeBackAsWritten) {
    test::ScratchDir dir;
    const auto p = dir / "j.lsj";
    {
        JournalWriter w(p, true);
        w.append(JournalRecord::Header, bytes(10, 1));
        w.append(JournalRecord::Profile, bytes(300, 2));
        w.append(JournalRecord::LineDone, bytes(4, 0));
        w.append(JournalRecord::SessionDone, {});
    }
    const auto r = readJournal(p);
    ASSERT_EQ(r.entries.size(), 4u);
    EXPECT_EQ(r.entries[0].type, JournalRecord::Header);
    EXPECT_EQ(r.entries[1].payload, bytes(300, 2));
    EXPECT_EQ(r.entries[3].type, JournalRecord::SessionDone);
    EXPECT_TRUE(r.entries[3].payload.empty());
    EXPECT_EQ(r.discardedBytes, 0u);
    EXPECT_EQ(r.validBytes, std::filesystem::file_size(p));
}

TEST(Journal, ATornTailIsDroppedAndTruncatedBeforeAppending) {
    test::ScratchDir dir;
    const auto p = dir / "j.lsj";
    writeSome(p, 5);
    const auto full = std::filesystem::file_size(p);
    for (std::uintmax_t cut : {1u, 4u, 9u, 30u}) {
        writeSome(p, 5);
        std::filesystem::resize_file(p, full - cut);  // the last record torn by a kill
        const auto r = readJournal(p);
        EXPECT_EQ(r.entries.size(), 4u) << cut;
        EXPECT_GT(r.discardedBytes, 0u);
        {
            JournalWriter w(p, false);
            EXPECT_EQ(w.truncatedBytes(), r.discardedBytes);
            w.append(JournalRecord::LineDone, bytes(4, 9));
        }
        const auto again = readJournal(p);
        ASSERT_EQ(again.entries.size(), 5u);
        EXPECT_EQ(again.entries[3].payload, bytes(43, 3));
        EXPECT_EQ(again.entries[4].type, JournalRecord::LineDone);
        EXPECT_EQ(again.discardedBytes, 0u);
    }
}

TEST(Journal, ADamagedRecordEndsTheValidPart) {
    test::ScratchDir dir;
    const auto p = dir / "j.lsj";
    writeSome(p, 5);
    {
        std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(8 + (4 + 1 + 40 + 4) + 20);  // inside the second record's payload
        f.put('\x7f');
    }
    const auto r = readJournal(p);
    EXPECT_EQ(r.entries.size(), 1u);
    EXPECT_GT(r.discardedBytes, 0u);
}

TEST(Journal, AnotherFileIsRefusedWithItsName) {
    test::ScratchDir dir;
    const auto p = dir / "notes.txt";
    std::ofstream(p) << "shopping list\n";
    try {
        readJournal(p);
        FAIL();
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("notes.txt"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("not a Lithoscan scan journal"), std::string::npos);
    }
    EXPECT_THROW(readJournal(dir / "missing.lsj"), IoError);
}
