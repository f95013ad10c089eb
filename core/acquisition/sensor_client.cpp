#include "acquisition/sensor_client.h"

#include <algorithm>
#include <cctype>
#include <utility>

#include "acquisition/deadline.h"

namespace lithoscan::acq {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// Looks like lines of text (a GRBL controller, a console): mostly printable with newlines.
bool looksLikeText(const std::vector<std::uint8_t>& b) {
    if (b.empty()) return false;
    std::size_t printable = 0, newlines = 0;
    for (auto c : b) {
        if (c == '\n') ++newlines;
        if (std::isprint(c) || c == '\r' || c == '\n' || c == '\t') ++printable;
    }
    return newlines > 0 && printable * 10 >= b.size() * 9;
}

std::string firstText(const std::vector<std::uint8_t>& b) {
    std::string s;
    for (auto c : b) {
        if (c == '\r' || c == '\n') {
            if (!s.empty()) break;
            continue;
        }
        if (std::isprint(c)) s += static_cast<char>(c);
        if (s.size() >= 60) break;
    }
    return s;
}

}  // namespace

SensorClient::SensorClient(Transport& transport, SensorClientOptions options) : t_(transport), opt_(std::move(options)) {
    lastFrame_ = lastBeatSent_ = Clock::now();
}

std::string SensorClient::port() const { return opt_.portName.empty() ? t_.description() : opt_.portName; }

bool SensorClient::send(MessageType type, std::uint32_t seq, std::vector<std::uint8_t> payload) {
    std::vector<std::uint8_t> wire{0};
    encodeFrame(Frame{hello_.version ? hello_.version : kProtocolVersion, static_cast<std::uint8_t>(type), seq, std::move(payload)}, wire);
    const auto r = t_.write(wire, milliseconds(1000));
    if (r.ok()) return true;
    failure_ = {SensorFailure::Kind::Disconnected, "sensor hub on " + port() + ": " + (r.message.empty() ? "write timed out" : r.message)};
    return false;
}

std::optional<Frame> SensorClient::request(MessageType type, std::vector<std::uint8_t> payload, milliseconds timeout) {
    const std::uint32_t seq = requestSeq_++;
    awaitedSeq_ = seq;
    awaitedType_ = static_cast<std::uint8_t>(type);
    reply_.reset();
    if (!send(type, seq, std::move(payload))) return std::nullopt;
    const auto deadline = Clock::now() + timeout;
    while (!reply_ && Clock::now() < deadline)
        if (!pump(std::min(timeLeft(deadline), milliseconds(50)))) break;
    awaitedType_ = 0;
    return std::exchange(reply_, std::nullopt);
}

SensorFailure SensorClient::connect() {
    failure_ = {};
    decoder_.reset();
    raw_.clear();
    framesSeen_ = 0;
    hello_ = {};
    hello_.version = 0;
    lastFrame_ = Clock::now();
    for (int attempt = 0; attempt < opt_.helloAttempts; ++attempt) {
        auto f = request(MessageType::Hello, HelloRequest{}.encode(), opt_.replyTimeout);
        if (failure_) return failure_;
        if (!f) continue;
        if (f->is(MessageType::Error)) {
            auto e = ErrorMessage::decode(f->payload);
            std::string text = parsedOk(e) ? std::get<ErrorMessage>(e).text : "";
            if (parsedOk(e) && std::get<ErrorMessage>(e).code == ErrorCode::UnsupportedVersion) {
                const auto d = std::get<ErrorMessage>(e).detail;
                return failure_ = {SensorFailure::Kind::Refused,
                                   "sensor hub on " + port() + " speaks protocol versions " + std::to_string(d >> 8) + ".." +
                                       std::to_string(d & 0xFF) + ", Lithoscan " + std::to_string(kMinProtocolVersion) + ".." +
                                       std::to_string(kProtocolVersion)};
            }
            return failure_ = {SensorFailure::Kind::Refused, "sensor hub on " + port() + " refused HELLO: " + text};
        }
        auto h = HelloReply::decode(f->payload);
        if (!parsedOk(h)) return failure_ = {SensorFailure::Kind::Protocol, "sensor hub on " + port() + ": " + std::get<PayloadError>(h).message};
        hello_ = std::get<HelloReply>(h);
        if (hello_.version < kMinProtocolVersion || hello_.version > kProtocolVersion)
            return failure_ = {SensorFailure::Kind::Refused, "sensor hub on " + port() + " chose protocol version " +
                                                                 std::to_string(hello_.version) + ", which Lithoscan does not speak"};
        if (hello_.heads.size() != 4)
            return failure_ = {SensorFailure::Kind::Protocol, "sensor hub on " + port() + " reports " +
                                                                  std::to_string(hello_.heads.size()) + " heads, the gantry has 4"};
        for (std::size_t i = 0; i < 4; ++i)
            if (hello_.heads[i].head != i || hello_.heads[i].nativePoints == 0 || hello_.heads[i].nativeSpacingUm == 0)
                return failure_ = {SensorFailure::Kind::Protocol, "sensor hub on " + port() + " sent an invalid calibration for head " +
                                                                      std::to_string(i)};
        return {};
    }
    // No HELLO reply: say what, if anything, came back.
    if (raw_.empty())
        return failure_ = {SensorFailure::Kind::NoAnswer, "sensor hub on " + port() + " does not answer (no reply to HELLO in " +
                                                              std::to_string(opt_.helloAttempts) + " tries of " +
                                                              std::to_string(opt_.replyTimeout.count()) + " ms)"};
    if (looksLikeText(raw_))
        return failure_ = {SensorFailure::Kind::NotAHub, "the device on " + port() + " sends text ('" + firstText(raw_) +
                                                             "'), not the sensor-hub protocol: is it the motion controller? "
                                                             "Check that the two ports are not swapped"};
    return failure_ = {SensorFailure::Kind::NotAHub, "the device on " + port() + " sends data that is not the sensor-hub protocol (" +
                                                         std::to_string(stats_.decodeErrors) + " undecodable frames, " +
                                                         std::to_string(raw_.size()) + " bytes, no valid reply to HELLO)"};
}

SensorFailure SensorClient::configure(const ConfigMessage& wanted) {
    std::optional<Frame> f;
    for (int attempt = 0; attempt < 3 && !f; ++attempt) {  // CONFIG is idempotent: a lost reply is retried
        f = request(MessageType::Config, wanted.encode(), opt_.replyTimeout);
        if (failure_) return failure_;
    }
    if (!f) return {SensorFailure::Kind::NoAnswer, "sensor hub on " + port() + " did not answer CONFIG"};
    if (f->is(MessageType::Error)) {
        auto e = ErrorMessage::decode(f->payload);
        return {SensorFailure::Kind::Refused, "sensor hub refused CONFIG: " + (parsedOk(e) ? std::get<ErrorMessage>(e).text : "")};
    }
    auto c = ConfigMessage::decode(f->payload);
    if (!parsedOk(c)) return {SensorFailure::Kind::Protocol, std::get<PayloadError>(c).message};
    config_ = std::get<ConfigMessage>(c);
    return {};
}

SensorFailure SensorClient::start() {
    for (int attempt = 0; attempt < 3; ++attempt) {
        auto f = request(MessageType::Start, {}, opt_.replyTimeout);
        if (failure_) return failure_;
        if (!f) continue;  // a lost reply: START is idempotent
        if (f->is(MessageType::Error)) {
            auto e = ErrorMessage::decode(f->payload);
            return {SensorFailure::Kind::Refused, "sensor hub refused START: " + (parsedOk(e) ? std::get<ErrorMessage>(e).text : "")};
        }
        auto m = StreamMark::decode(f->payload);
        if (!parsedOk(m)) return {SensorFailure::Kind::Protocol, std::get<PayloadError>(m).message};
        mark_ = std::get<StreamMark>(m).nextSequence;
        if (!haveExpected_) {
            haveExpected_ = true;
            expected_ = mark_;
        } else {
            markMissingUpTo(mark_);
        }
        return {};
    }
    return {SensorFailure::Kind::NoAnswer, "sensor hub on " + port() + " did not answer START"};
}

SensorFailure SensorClient::stop() {
    for (int attempt = 0; attempt < 3; ++attempt) {
        auto f = request(MessageType::Stop, {}, opt_.replyTimeout);
        if (failure_) return failure_;
        if (!f) continue;  // STOP is idempotent too
        auto m = StreamMark::decode(f->payload);
        if (!parsedOk(m)) return {SensorFailure::Kind::Protocol, std::get<PayloadError>(m).message};
        mark_ = std::get<StreamMark>(m).nextSequence;
        markMissingUpTo(mark_);
        return {};
    }
    return {SensorFailure::Kind::NoAnswer, "sensor hub on " + port() + " did not answer STOP"};
}

void SensorClient::resetStream() {
    haveExpected_ = false;
    missing_.clear();
    givenUp_.clear();
}

void SensorClient::markMissingUpTo(std::uint32_t next) {
    if (!haveExpected_) return;
    const auto now = Clock::now();
    // Sequence numbers are 32-bit and never wrap within a session (2^32 profiles).
    while (expected_ < next) {
        missing_.emplace(expected_, Missing{now, now - opt_.resendRetry, 0});
        ++expected_;
    }
}

void SensorClient::handle(Frame&& f) {
    ++framesSeen_;
    lastFrame_ = Clock::now();
    if (awaitedType_ != 0 && f.sequence == awaitedSeq_ &&
        (f.type == (awaitedType_ | kReplyFlag) || f.is(MessageType::Error))) {
        reply_ = std::move(f);
        return;
    }
    if (f.is(MessageType::Profile)) {
        auto p = ProfileMessage::decode(f.payload);
        if (!parsedOk(p)) {
            ++stats_.decodeErrors;
            return;  // its sequence stays missing and is asked for again
        }
        const std::uint32_t s = f.sequence;
        if (!haveExpected_) return;  // not streaming for us (e.g. a previous host's stream)
        if (s >= expected_) {
            markMissingUpTo(s);
            expected_ = s + 1;
        } else if (auto it = missing_.find(s); it != missing_.end()) {
            missing_.erase(it);
            ++stats_.recovered;
        } else if (givenUp_.erase(s)) {
            ++stats_.recovered;  // late: the session may already plan a rescan, and drops it by place
        } else {
            ++stats_.duplicates;
            return;
        }
        ++stats_.profiles;
        if (sink_) sink_(s, std::get<ProfileMessage>(p));
        return;
    }
    if (f.is(MessageType::Heartbeat)) {
        auto b = HubHeartbeat::decode(f.payload);
        if (parsedOk(b)) markMissingUpTo(std::get<HubHeartbeat>(b).nextSequence);
        return;
    }
    if (f.is(MessageType::Error)) {
        auto e = ErrorMessage::decode(f.payload);
        if (parsedOk(e) && std::get<ErrorMessage>(e).code == ErrorCode::ResendUnavailable) {
            const auto& m = std::get<ErrorMessage>(e);
            for (std::uint32_t s = m.detail; s != m.detail + m.count; ++s)
                if (missing_.erase(s)) {
                    lost_.push_back(s);
                    ++stats_.lost;
                }
        }
        return;
    }
}

void SensorClient::serviceResends() {
    const auto now = Clock::now();
    std::vector<std::uint32_t> ask;
    for (auto it = missing_.begin(); it != missing_.end();) {
        Missing& m = it->second;
        const auto wait = m.attempts == 0 ? opt_.resendDelay : opt_.resendRetry;
        if (now - (m.attempts == 0 ? m.seen : m.lastAsked) >= wait) {
            if (m.attempts >= opt_.resendAttempts) {
                lost_.push_back(it->first);
                givenUp_.insert(it->first);
                if (givenUp_.size() > 65536) givenUp_.erase(givenUp_.begin());
                ++stats_.lost;
                it = missing_.erase(it);
                continue;
            }
            ++m.attempts;
            m.lastAsked = now;
            ask.push_back(it->first);
        }
        ++it;
    }
    for (std::size_t i = 0; i < ask.size();) {
        std::size_t j = i + 1;
        while (j < ask.size() && ask[j] == ask[j - 1] + 1 && j - i < ResendRequest::kMaxCount) ++j;
        ++stats_.resendRequests;
        if (!send(MessageType::Resend, 0, ResendRequest{ask[i], static_cast<std::uint16_t>(j - i)}.encode())) return;
        i = j;
    }
}

bool SensorClient::pump(milliseconds timeout) {
    if (failure_.kind == SensorFailure::Kind::Disconnected) return false;
    std::uint8_t buf[8192];
    const auto r = t_.read(buf, timeout);
    if (r.status == IoStatus::Disconnected) {
        failure_ = {SensorFailure::Kind::Disconnected, "sensor hub on " + port() + ": " + r.message};
        return false;
    }
    if (r.ok()) {
        if (raw_.size() < 512) raw_.insert(raw_.end(), buf, buf + std::min<std::size_t>(r.bytes, 512 - raw_.size()));
        decoder_.feed(std::span(buf, r.bytes), [&](DecodeResult&& d) {
            if (auto* f = std::get_if<Frame>(&d)) handle(std::move(*f));
            else ++stats_.decodeErrors;
        });
    }
    const auto now = Clock::now();
    if (hello_.version != 0) {
        if (now - lastFrame_ > opt_.linkTimeout) {
            failure_ = {SensorFailure::Kind::Disconnected, "sensor hub on " + port() + ": no valid frame for " +
                                                               std::to_string(opt_.linkTimeout.count()) + " ms"};
            return false;
        }
        if (now - lastBeatSent_ >= opt_.heartbeatPeriod) {
            lastBeatSent_ = now;
            if (!send(MessageType::Heartbeat, 0, {})) return false;
        }
        serviceResends();
    }
    return !failure_;
}

bool SensorClient::settled(std::uint32_t upTo) const {
    if (haveExpected_ && expected_ < upTo) return false;
    return missing_.empty() || missing_.begin()->first >= upTo;
}

std::vector<std::uint32_t> SensorClient::takeLost() { return std::exchange(lost_, {}); }

}  // namespace lithoscan::acq
