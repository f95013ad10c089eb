// The scan journal: every frame a session receives is appended to the session folder as it
// arrives, in a crash-safe format (docs/acquisition.md): an append-only file of records
//
//   u32 length | u8 type | payload (length bytes) | u32 CRC-32 of type and payload
//
// after an 8-byte file header "LSJOURN1". Each record is one write(2), so a killed process
// leaves at most one torn record at the end; data is flushed to the disk (fdatasync) at least
// every `syncInterval` and at the end of every line, so a power cut loses at most that much.
// Opening for append reads every complete record and truncates a torn or damaged tail.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <vector>

namespace lithoscan::acq {

enum class JournalRecord : std::uint8_t {
    Header = 1,       // JSON: the session's plan and the hub's HELLO
    Profile = 2,      // u32 line index, then the PROFILE payload as received
    LineDone = 3,     // u32 line index: every profile of the line is in the journal
    SessionDone = 4,  // empty: the scan is complete
};

struct JournalEntry {
    JournalRecord type;
    std::vector<std::uint8_t> payload;
};

struct JournalReadResult {
    std::vector<JournalEntry> entries;
    std::uint64_t validBytes = 0;     // where the last complete record ends
    std::uint64_t discardedBytes = 0; // a torn or damaged tail after it
};

// Reads every complete, intact record; stops at the first one that is not. Throws IoError when
// the file cannot be read or is not a journal.
JournalReadResult readJournal(const std::filesystem::path& path);

class JournalWriter {
public:
    // Creates the file (fresh = true: replaces it) or opens it for append after truncating what
    // readJournal would not accept. Throws IoError.
    JournalWriter(const std::filesystem::path& path, bool fresh,
                  std::chrono::milliseconds syncInterval = std::chrono::milliseconds(500));
    ~JournalWriter();
    JournalWriter(const JournalWriter&) = delete;
    JournalWriter& operator=(const JournalWriter&) = delete;

    void append(JournalRecord type, std::span<const std::uint8_t> payload);
    void sync();  // fdatasync now
    std::uint64_t bytes() const noexcept { return size_; }
    std::uint64_t truncatedBytes() const noexcept { return truncated_; }

private:
    std::filesystem::path path_;
    int fd_ = -1;
    std::uint64_t size_ = 0, truncated_ = 0;
    std::chrono::milliseconds interval_;
    std::chrono::steady_clock::time_point lastSync_;
    std::vector<std::uint8_t> buf_;
};

}  // namespace lithoscan::acq
