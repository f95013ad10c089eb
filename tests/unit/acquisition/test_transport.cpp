// Transports (acquisition/transport.h) over real pseudo-terminals: data both ways, timeouts,
// a hang-up reported as Disconnected (not as a timeout, libserialport 0.1.1's fault), reopening
// through the symlink after the far end came back, and clear errors for bad paths.
#include <gtest/gtest.h>

#include <thread>

#include "acquisition/pty.h"
#include "acquisition/transport.h"
#include "test_support.h"

using namespace lithoscan::acq;
using namespace std::chrono_literals;

namespace {

std::unique_ptr<Transport> mustOpen(const std::string& path) {
    auto r = openTransport(path);
    if (auto* e = std::get_if<OpenError>(&r)) {
        ADD_FAILURE() << e->message;
        return nullptr;
    }
    return std::move(std::get<std::unique_ptr<Transport>>(r));
}

std::string readText(Transport& t, std::size_t n) {
    std::string s;
    std::uint8_t buf[256];
    for (int i = 0; i < 100 && s.size() < n; ++i) {
        auto r = t.read(buf, 100ms);
        if (r.ok()) s.append(reinterpret_cast<char*>(buf), r.bytes);
        else if (r.status != IoStatus::Timeout) break;
    }
    return s;
}

}  // namespace

TEST(Transport, BytesFlowBothWaysOverAPty) {
    PtyMaster master;
    auto t = mustOpen(master.slavePath());
    ASSERT_TRUE(t);
    EXPECT_NE(t->description().find("POSIX"), std::string::npos);
    ASSERT_TRUE(t->write(std::string_view("hello\n"), 1s).ok());
    std::uint8_t buf[64];
    std::string got;
    for (int i = 0; i < 50 && got.size() < 6; ++i) {
        auto r = master.read(buf, 100ms);
        if (r.ok()) got.append(reinterpret_cast<char*>(buf), r.bytes);
    }
    EXPECT_EQ(got, "hello\n");
    const std::string reply(3000, 'x');  // more than one read's worth, raw (no echo, no CR)
    ASSERT_TRUE(master.write(std::span(reinterpret_cast<const std::uint8_t*>(reply.data()), reply.size()), 1s).ok());
    EXPECT_EQ(readText(*t, reply.size()), reply);
}

TEST(Transport, SilenceIsATimeoutAndAHangUpIsADisconnect) {
    auto master = std::make_unique<PtyMaster>();
    auto t = mustOpen(master->slavePath());
    ASSERT_TRUE(t);
    std::uint8_t buf[16];
    EXPECT_EQ(t->read(buf, 50ms).status, IoStatus::Timeout);
    master.reset();  // the simulator goes away
    const auto r = t->read(buf, 2s);
    EXPECT_EQ(r.status, IoStatus::Disconnected) << r.message;
}

TEST(Transport, ReopensThroughTheSymlinkAfterAHangUp) {
    lithoscan::test::ScratchDir dir;
    PtyMaster master(dir / "motion");
    auto t = mustOpen((dir / "motion").string());
    ASSERT_TRUE(t);
    const std::string first = master.slavePath();
    master.hangUpAndReopen();
    EXPECT_NE(master.slavePath(), first);
    std::uint8_t buf[16];
    EXPECT_EQ(t->read(buf, 2s).status, IoStatus::Disconnected);
    t = mustOpen((dir / "motion").string());
    ASSERT_TRUE(t);
    ASSERT_TRUE(t->write(std::string_view("?"), 1s).ok());
    IoResult r;
    for (int i = 0; i < 50; ++i)
        if ((r = master.read(buf, 100ms)).ok()) break;
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(buf[0], '?');
}

TEST(Transport, MasterWithoutClientWaitsInsteadOfFailing) {
    PtyMaster master;
    std::uint8_t buf[16];
    const auto r = master.read(buf, 60ms);  // EIO: no client has the slave open
    EXPECT_NE(r.status, IoStatus::Ok);
}

TEST(Transport, BadPathsGiveErrorsThatNameThem) {
    auto r = openTransport("/nonexistent/ttyLITHO0");
    ASSERT_TRUE(std::holds_alternative<OpenError>(r));
    EXPECT_NE(std::get<OpenError>(r).message.find("/nonexistent/ttyLITHO0"), std::string::npos);
    auto sp = openTransport("/dev/null", {}, TransportKind::Serialport);
    ASSERT_TRUE(std::holds_alternative<OpenError>(sp));
    EXPECT_NE(std::get<OpenError>(sp).message.find("/dev/null"), std::string::npos);
    SerialSettings odd;
    odd.baudRate = 12345;
    PtyMaster master;
    auto bad = openTransport(master.slavePath(), odd);
    ASSERT_TRUE(std::holds_alternative<OpenError>(bad));
    EXPECT_NE(std::get<OpenError>(bad).message.find("baud"), std::string::npos);
}

TEST(Transport, ListingPortsDoesNotThrow) {
    // The build machine may have no serial port at all; the listing must still work.
    std::vector<PortInfo> ports;
    EXPECT_NO_THROW(ports = listSerialPorts());
    for (const auto& p : ports) EXPECT_FALSE(p.path.empty());
}

TEST(Transport, BackoffDoublesUpToItsCap) {
    Backoff b(100ms, 800ms);
    EXPECT_EQ(b.next(), 100ms);
    EXPECT_EQ(b.next(), 200ms);
    EXPECT_EQ(b.next(), 400ms);
    EXPECT_EQ(b.next(), 800ms);
    EXPECT_EQ(b.next(), 800ms);
    EXPECT_EQ(b.attempts(), 5);
    b.reset();
    EXPECT_EQ(b.next(), 100ms);
}
