// The host side of the sensor-hub protocol (docs/protocol.md sections 7 and 8): HELLO with
// version negotiation, CONFIG, START/STOP, and a stream tracker that accepts each PROFILE once,
// drops duplicates, asks for lost ones with RESEND and hands those it cannot recover to the
// caller (the scan session rescans them). Single-threaded and pumped like GrblClient; every
// wait has a deadline, failures are values.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "acquisition/hub_protocol.h"
#include "acquisition/transport.h"

namespace lithoscan::acq {

struct SensorFailure {
    enum class Kind : std::uint8_t { None, NoAnswer, NotAHub, Refused, Disconnected, Protocol } kind = Kind::None;
    std::string message;
    explicit operator bool() const noexcept { return kind != Kind::None; }
};

struct SensorClientOptions {
    std::chrono::milliseconds replyTimeout{500};
    int helloAttempts = 3;
    std::chrono::milliseconds linkTimeout{1500};     // no valid frame for this long: link lost
    std::chrono::milliseconds heartbeatPeriod{1000};  // the host's HEARTBEAT
    std::chrono::milliseconds resendDelay{50};        // first RESEND after a gap is seen
    std::chrono::milliseconds resendRetry{300};
    int resendAttempts = 5;
    std::string portName;  // for messages
};

struct SensorStats {
    std::uint64_t profiles = 0, duplicates = 0, decodeErrors = 0, resendRequests = 0, recovered = 0, lost = 0;
};

class SensorClient {
public:
    using ProfileSink = std::function<void(std::uint32_t sequence, const ProfileMessage&)>;

    SensorClient(Transport& transport, SensorClientOptions options = {});

    SensorFailure connect();  // HELLO, up to helloAttempts times
    const HelloReply& hello() const noexcept { return hello_; }
    SensorFailure configure(const ConfigMessage& wanted);
    const ConfigMessage& config() const noexcept { return config_; }
    // START / STOP; the reply's next sequence is kept (lastMark()).
    SensorFailure start();
    SensorFailure stop();
    std::uint32_t lastMark() const noexcept { return mark_; }

    // Reads and handles frames for up to `timeout`, sends RESENDs and heartbeats that are due.
    // False once the link is lost (failure() says why).
    bool pump(std::chrono::milliseconds timeout);
    void onProfile(ProfileSink sink) { sink_ = std::move(sink); }

    // True when every sequence below `upTo` was received or declared lost.
    bool settled(std::uint32_t upTo) const;
    // Sequences given up on since the last call (RESEND failed or unavailable).
    std::vector<std::uint32_t> takeLost();
    std::size_t missingCount() const noexcept { return missing_.size(); }
    // Forget the stream position (after a reconnect the session rescans what is unsettled).
    void resetStream();

    const SensorStats& stats() const noexcept { return stats_; }
    const SensorFailure& failure() const noexcept { return failure_; }

private:
    struct Missing {
        std::chrono::steady_clock::time_point seen, lastAsked;
        int attempts = 0;
    };
    bool send(MessageType type, std::uint32_t seq, std::vector<std::uint8_t> payload);
    std::optional<Frame> request(MessageType type, std::vector<std::uint8_t> payload, std::chrono::milliseconds timeout);
    void handle(Frame&& f);
    void markMissingUpTo(std::uint32_t next);
    void serviceResends();
    std::string port() const;

    Transport& t_;
    SensorClientOptions opt_;
    FrameDecoder decoder_;
    HelloReply hello_;
    ConfigMessage config_;
    std::uint32_t requestSeq_ = 1, mark_ = 0;
    std::optional<Frame> reply_;       // the reply awaited by request()
    std::uint32_t awaitedSeq_ = 0;
    std::uint8_t awaitedType_ = 0;
    bool haveExpected_ = false;
    std::uint32_t expected_ = 0;
    std::map<std::uint32_t, Missing> missing_;
    std::vector<std::uint32_t> lost_;
    std::set<std::uint32_t> givenUp_;  // reported lost; still accepted if they turn up late
    std::chrono::steady_clock::time_point lastFrame_, lastBeatSent_;
    std::vector<std::uint8_t> raw_;    // first bytes received, to name a wrong device
    std::uint64_t framesSeen_ = 0;
    SensorStats stats_;
    SensorFailure failure_;
    ProfileSink sink_;
};

}  // namespace lithoscan::acq
