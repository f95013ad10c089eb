// The sensor-hub protocol (acquisition/hub_protocol.h) against docs/protocol.md: the spec's
// example frames byte for byte, round trips of every message, and damaged input as values.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "acquisition/hub_protocol.h"
#include "base/error.h"

using namespace lithoscan;
using namespace lithoscan::acq;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes hex(const std::string& s) {
    std::istringstream in(s);
    Bytes b;
    unsigned v;
    while (in >> std::hex >> v) b.push_back(static_cast<std::uint8_t>(v));
    return b;
}

std::vector<DecodeResult> decodeAll(const Bytes& wire, std::size_t chunk = 0) {
    FrameDecoder d;
    std::vector<DecodeResult> out;
    auto sink = [&](DecodeResult&& r) { out.push_back(std::move(r)); };
    if (chunk == 0) {
        d.feed(wire, sink);
    } else {
        for (std::size_t i = 0; i < wire.size(); i += chunk)
            d.feed(std::span(wire).subspan(i, std::min(chunk, wire.size() - i)), sink);
    }
    return out;
}

const Frame& frameOf(const DecodeResult& r) { return std::get<Frame>(r); }

// By value: the Parsed is usually a temporary.
template <class T>
T ok(Parsed<T> p) {
    if (!parsedOk(p)) {
        ADD_FAILURE() << std::get<PayloadError>(p).message;
        return T{};
    }
    return std::get<T>(std::move(p));
}

// docs/protocol.md section 8, examples 1 and 2.
const char* kStopWire = "04 01 04 07 01 01 01 01 05 5c cb c2 40 00";
const char* kProfileWire =
    "06 01 05 45 23 01 02 1c 02 01 02 03 02 02 02 08 04 a0 86 01 04 84 d2 03 04 40 42 0f 01 01 01 01 "
    "03 39 30 01 05 c6 fa 9b 93 00";

}  // namespace

TEST(HubProtocol, EncodesTheSpecExamplesByteForByte) {
    Frame stop{kProtocolVersion, static_cast<std::uint8_t>(MessageType::Stop), 7, {}};
    EXPECT_EQ(packFrame(stop), hex("01 04 07 00 00 00 00 00 5c cb c2 40"));
    EXPECT_EQ(encodeFrame(stop), hex(kStopWire));

    ProfileMessage p;
    p.head = 1;
    p.first = 3;
    p.total = 8;
    p.encoderXUm = 100000;
    p.encoderYUm = 250500;
    p.timestampUs = 1000000;
    p.ranges = {12345, 0};
    Frame f{kProtocolVersion, static_cast<std::uint8_t>(MessageType::Profile), 0x12345, p.encode()};
    EXPECT_EQ(encodeFrame(f), hex(kProfileWire));
}

TEST(HubProtocol, DecodesTheSpecExamples) {
    auto out = decodeAll(hex(std::string(kStopWire) + " " + kProfileWire));
    ASSERT_EQ(out.size(), 2u);
    const Frame& stop = frameOf(out[0]);
    EXPECT_TRUE(stop.is(MessageType::Stop));
    EXPECT_EQ(stop.sequence, 7u);
    EXPECT_TRUE(stop.payload.empty());
    const Frame& f = frameOf(out[1]);
    ASSERT_TRUE(f.is(MessageType::Profile));
    EXPECT_EQ(f.sequence, 0x12345u);
    const auto& p = ok(ProfileMessage::decode(f.payload));
    EXPECT_EQ(p.head, 1);
    EXPECT_EQ(p.first, 3);
    EXPECT_EQ(p.total, 8);
    EXPECT_EQ(p.encoderXUm, 100000);
    EXPECT_EQ(p.encoderYUm, 250500);
    EXPECT_EQ(p.timestampUs, 1000000u);
    EXPECT_EQ(p.ranges, (std::vector<std::uint16_t>{12345, 0}));
}

TEST(HubProtocol, EveryMessageRoundTrips) {
    HelloReply hello;
    hello.version = 1;
    hello.deviceId = "LSHUB-SIM-0001";
    hello.firmware = "sim 1.0.0";
    for (std::uint8_t h = 0; h < 4; ++h) {
        HeadCalibration c;
        c.head = h;
        c.flags = h >= 2 ? 1 : 0;
        c.offset = {1.5f * h, -2.0f, 86.6f};
        c.rotation = {0.001f, -0.002f, 0.0005f * h};
        c.rangeMin = 50;
        c.rangeMax = 150;
        hello.heads.push_back(c);
    }
    const auto& hb = ok(HelloReply::decode(hello.encode()));
    EXPECT_EQ(hb.deviceId, "LSHUB-SIM-0001");
    EXPECT_EQ(hb.firmware, "sim 1.0.0");
    ASSERT_EQ(hb.heads.size(), 4u);
    EXPECT_TRUE(hb.heads[3].underGlass());
    EXPECT_FALSE(hb.heads[0].underGlass());
    EXPECT_FLOAT_EQ(hb.heads[2].offset[0], 3.0f);
    EXPECT_FLOAT_EQ(hb.heads[3].rotation[2], 0.0015f);
    EXPECT_EQ(hello.encode().size(), 36u + 4 * HeadCalibration::kSize);

    const auto& hr = ok(HelloRequest::decode(HelloRequest{1, 3}.encode()));
    EXPECT_EQ(hr.minVersion, 1);
    EXPECT_EQ(hr.maxVersion, 3);

    ConfigMessage cfg{250, 2, 300, 0x05};
    const auto& c2 = ok(ConfigMessage::decode(cfg.encode()));
    EXPECT_EQ(c2.pitchUm, 250u);
    EXPECT_EQ(c2.lateralStep, 2);
    EXPECT_EQ(c2.exposureUs, 300);
    EXPECT_EQ(c2.headMask, 0x05);

    EXPECT_EQ(ok(StreamMark::decode(StreamMark{123456}.encode())).nextSequence, 123456u);

    HubHeartbeat beat{HubState::Streaming, 900, 100, 77};
    const auto& b2 = ok(HubHeartbeat::decode(beat.encode()));
    EXPECT_EQ(b2.state, HubState::Streaming);
    EXPECT_EQ(b2.nextSequence, 900u);
    EXPECT_EQ(b2.oldestSequence, 100u);
    EXPECT_EQ(b2.timestampUs, 77u);

    const auto& rs = ok(ResendRequest::decode(ResendRequest{4000000000u, 17}.encode()));
    EXPECT_EQ(rs.first, 4000000000u);
    EXPECT_EQ(rs.count, 17);

    ErrorMessage err{ErrorCode::ResendUnavailable, 42, 3, "gone"};
    const auto& e2 = ok(ErrorMessage::decode(err.encode()));
    EXPECT_EQ(e2.code, ErrorCode::ResendUnavailable);
    EXPECT_EQ(e2.detail, 42u);
    EXPECT_EQ(e2.count, 3);
    EXPECT_EQ(e2.text, "gone");
}

TEST(HubProtocol, MalformedPayloadsAreValuesNotCrashes) {
    EXPECT_FALSE(parsedOk(HelloReply::decode(Bytes(10, 1))));
    EXPECT_FALSE(parsedOk(ConfigMessage::decode(Bytes(11, 0))));
    EXPECT_FALSE(parsedOk(ResendRequest::decode(ResendRequest{1, 0}.encode())));
    ProfileMessage p;
    p.total = 4;
    p.first = 3;
    p.ranges = {1, 2};  // 3 + 2 > 4
    auto r = ProfileMessage::decode(p.encode());
    ASSERT_FALSE(parsedOk(r));
    EXPECT_NE(std::get<PayloadError>(r).message.find("PROFILE"), std::string::npos);
    Bytes truncated = ProfileMessage{}.encode();
    truncated.pop_back();
    EXPECT_FALSE(parsedOk(ProfileMessage::decode(truncated)));
}

TEST(HubProtocol, LargestPayloadRoundTripsAndLargerIsRefused) {
    ProfileMessage p;
    p.total = ProfileMessage::kMaxRanges;
    p.ranges.assign(ProfileMessage::kMaxRanges, 0);  // all zeros: the worst case for COBS
    for (std::size_t i = 0; i < p.ranges.size(); i += 3) p.ranges[i] = static_cast<std::uint16_t>(i);
    Frame f{kProtocolVersion, static_cast<std::uint8_t>(MessageType::Profile), 1, p.encode()};
    const auto wire = encodeFrame(f);
    EXPECT_LE(wire.size(), kMaxEncodedFrame + 1);
    auto out = decodeAll(wire);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(ok(ProfileMessage::decode(frameOf(out[0]).payload)).ranges, p.ranges);
    f.payload.resize(kMaxPayload + 1);
    EXPECT_THROW(encodeFrame(f), InvalidArgument);
}

TEST(HubProtocol, SplitAcrossReadsDecodesTheSame) {
    Bytes wire;
    for (std::uint32_t s = 0; s < 50; ++s) {
        ProfileMessage p;
        p.head = s % 4;
        p.total = 100;
        p.ranges.assign(s + 1, static_cast<std::uint16_t>(s * 256));  // low bytes zero
        encodeFrame(Frame{1, static_cast<std::uint8_t>(MessageType::Profile), s, p.encode()}, wire);
    }
    for (std::size_t chunk : {1u, 2u, 7u, 64u, 100000u}) {
        auto out = decodeAll(wire, chunk);
        ASSERT_EQ(out.size(), 50u) << chunk;
        for (std::uint32_t s = 0; s < 50; ++s) EXPECT_EQ(frameOf(out[s]).sequence, s);
    }
}

TEST(HubProtocol, GarbageBecomesErrorsAndTheDecoderResynchronises) {
    const Bytes good = hex(kStopWire);
    Bytes wire = good;
    // 1. A flipped byte: the CRC (or COBS) catches it.
    Bytes flipped = good;
    flipped[2] ^= 0x40;  // the type byte (a data byte, not a COBS code)
    wire.insert(wire.end(), flipped.begin(), flipped.end());
    // 2. Line noise without a delimiter for longer than any frame.
    Bytes noise(kMaxEncodedFrame + 100, 0x55);
    noise.push_back(0);
    wire.insert(wire.end(), noise.begin(), noise.end());
    // 3. A truncated frame (its tail lost), then a good one.
    wire.insert(wire.end(), good.begin(), good.begin() + 6);
    wire.push_back(0);
    // 4. Idle zeros are not frames.
    wire.insert(wire.end(), {0, 0, 0});
    wire.insert(wire.end(), good.begin(), good.end());

    auto out = decodeAll(wire);
    ASSERT_EQ(out.size(), 5u);
    EXPECT_TRUE(std::holds_alternative<Frame>(out[0]));
    ASSERT_TRUE(std::holds_alternative<DecodeError>(out[1]));
    EXPECT_EQ(std::get<DecodeError>(out[1]).kind, DecodeErrorKind::BadCrc);
    EXPECT_EQ(std::get<DecodeError>(out[1]).streamOffset, good.size());
    EXPECT_NE(std::get<DecodeError>(out[1]).message().find("bad CRC in the frame at byte 14"), std::string::npos);
    ASSERT_TRUE(std::holds_alternative<DecodeError>(out[2]));
    EXPECT_EQ(std::get<DecodeError>(out[2]).kind, DecodeErrorKind::TooLong);
    ASSERT_TRUE(std::holds_alternative<DecodeError>(out[3]));
    EXPECT_TRUE(std::get<DecodeError>(out[3]).kind == DecodeErrorKind::BadCobs ||
                std::get<DecodeError>(out[3]).kind == DecodeErrorKind::TooShort);
    ASSERT_TRUE(std::holds_alternative<Frame>(out[4]));
    EXPECT_TRUE(frameOf(out[4]).is(MessageType::Stop));
}

TEST(HubProtocol, HeaderFaultsAreNamed) {
    auto decodeOne = [](Bytes packet) {
        Bytes wire = cobsEncode(packet);
        wire.push_back(0);
        auto out = decodeAll(wire);
        EXPECT_EQ(out.size(), 1u);
        return std::get<DecodeError>(out.at(0)).kind;
    };
    Frame f{kProtocolVersion, static_cast<std::uint8_t>(MessageType::Heartbeat), 1, {1, 2, 3}};
    Bytes packet = packFrame(f);
    Bytes longer = packet;
    longer.insert(longer.begin() + 8, 0xAA);  // length field now disagrees
    EXPECT_EQ(decodeOne(longer), DecodeErrorKind::BadLength);
    EXPECT_EQ(decodeOne(Bytes(packet.begin(), packet.begin() + 10)), DecodeErrorKind::TooShort);
    f.version = 9;
    EXPECT_EQ(decodeOne(packFrame(f)), DecodeErrorKind::BadVersion);
}

TEST(HubProtocol, RandomCorruptionNeverYieldsAWrongFrame) {
    // Every frame that the decoder accepts after random byte corruption is one that was sent.
    std::mt19937 rng(11);
    std::vector<Bytes> payloads;
    Bytes wire;
    for (std::uint32_t s = 0; s < 400; ++s) {
        ProfileMessage p;
        p.total = 64;
        p.ranges.resize(rng() % 64);
        for (auto& r : p.ranges) r = static_cast<std::uint16_t>(rng() % 3 == 0 ? 0 : rng());
        p.first = 0;
        payloads.push_back(p.encode());
        encodeFrame(Frame{1, static_cast<std::uint8_t>(MessageType::Profile), s, payloads.back()}, wire);
    }
    for (auto& b : wire)
        if (rng() % 1000 == 0) b = static_cast<std::uint8_t>(rng());
    std::size_t good = 0, bad = 0;
    for (const auto& r : decodeAll(wire)) {
        if (const Frame* f = std::get_if<Frame>(&r)) {
            ASSERT_LT(f->sequence, payloads.size());
            EXPECT_EQ(f->payload, payloads[f->sequence]);
            ++good;
        } else {
            ++bad;
        }
    }
    EXPECT_GT(good, 300u);
    EXPECT_GT(bad, 0u);
}
