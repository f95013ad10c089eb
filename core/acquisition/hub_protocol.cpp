#include "acquisition/hub_protocol.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "acquisition/byte_buffer.h"
#include "acquisition/crc32.h"
#include "base/error.h"

namespace lithoscan::acq {

const char* messageTypeName(std::uint8_t type) noexcept {
    static thread_local char buf[24];
    const char* base = nullptr;
    switch (static_cast<MessageType>(type & ~kReplyFlag)) {
        case MessageType::Hello: base = "HELLO"; break;
        case MessageType::Config: base = "CONFIG"; break;
        case MessageType::Start: base = "START"; break;
        case MessageType::Stop: base = "STOP"; break;
        case MessageType::Profile: base = "PROFILE"; break;
        case MessageType::Heartbeat: base = "HEARTBEAT"; break;
        case MessageType::Resend: base = "RESEND"; break;
        case MessageType::Error: base = "ERROR"; break;
    }
    if (!base) {
        std::snprintf(buf, sizeof buf, "0x%02x", static_cast<unsigned>(type));
        return buf;
    }
    if (!(type & kReplyFlag)) return base;
    std::snprintf(buf, sizeof buf, "%s reply", base);
    return buf;
}

std::vector<std::uint8_t> packFrame(const Frame& frame) {
    if (frame.payload.size() > kMaxPayload)
        throw InvalidArgument("sensor-hub frame payload of " + std::to_string(frame.payload.size()) +
                              " bytes exceeds the protocol's " + std::to_string(kMaxPayload));
    std::vector<std::uint8_t> packet;
    packet.reserve(kHeaderSize + frame.payload.size() + kCrcSize);
    ByteWriter w(packet);
    w.put(frame.version).put(frame.type).put(frame.sequence).put(static_cast<std::uint16_t>(frame.payload.size()));
    w.putBytes(frame.payload);
    w.put(crc32(packet));
    return packet;
}

void encodeFrame(const Frame& frame, std::vector<std::uint8_t>& out) {
    const auto packet = packFrame(frame);
    cobsEncode(packet, out);
    out.push_back(0);
}

std::vector<std::uint8_t> encodeFrame(const Frame& frame) {
    std::vector<std::uint8_t> out;
    encodeFrame(frame, out);
    return out;
}

const char* decodeErrorName(DecodeErrorKind k) noexcept {
    switch (k) {
        case DecodeErrorKind::BadCobs: return "bad COBS encoding";
        case DecodeErrorKind::TooShort: return "frame too short";
        case DecodeErrorKind::TooLong: return "frame too long (no delimiter)";
        case DecodeErrorKind::BadLength: return "length field disagrees with the frame";
        case DecodeErrorKind::BadCrc: return "bad CRC";
        case DecodeErrorKind::BadVersion: return "unsupported protocol version";
    }
    return "unknown decode error";
}

std::string DecodeError::message() const {
    std::string s = std::string(decodeErrorName(kind)) + " in the frame at byte " + std::to_string(streamOffset);
    if (!bytes.empty()) {
        s += " (";
        char hex[4];
        for (std::size_t i = 0; i < bytes.size() && i < 16; ++i) {
            std::snprintf(hex, sizeof hex, i ? " %02x" : "%02x", static_cast<unsigned>(bytes[i]));
            s += hex;
        }
        if (bytes.size() > 16) s += " ...";
        s += ")";
    }
    return s;
}

void FrameDecoder::reset() {
    piece_.clear();
    overlong_ = false;
    pieceStart_ = offset_;
}

void FrameDecoder::finishPiece(const Sink& sink) {
    auto fail = [&](DecodeErrorKind kind) {
        ++errors_;
        DecodeError e{kind, pieceStart_, {}};
        e.bytes.assign(piece_.begin(), piece_.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(piece_.size(), 64)));
        sink(std::move(e));
    };
    if (overlong_) {
        fail(DecodeErrorKind::TooLong);
        return;
    }
    if (piece_.empty()) return;
    if (!cobsDecode(piece_, decoded_)) return fail(DecodeErrorKind::BadCobs);
    if (decoded_.size() < kHeaderSize + kCrcSize) return fail(DecodeErrorKind::TooShort);
    ByteReader r(decoded_);
    Frame f;
    f.version = r.get<std::uint8_t>();
    f.type = r.get<std::uint8_t>();
    f.sequence = r.get<std::uint32_t>();
    const std::uint16_t length = r.get<std::uint16_t>();
    if (kHeaderSize + length + kCrcSize != decoded_.size()) return fail(DecodeErrorKind::BadLength);
    std::uint32_t crc;
    std::memcpy(&crc, decoded_.data() + kHeaderSize + length, 4);
    if constexpr (std::endian::native == std::endian::big) crc = __builtin_bswap32(crc);
    if (crc != crc32(std::span(decoded_.data(), kHeaderSize + length))) return fail(DecodeErrorKind::BadCrc);
    if (f.version < kMinProtocolVersion || f.version > kProtocolVersion) return fail(DecodeErrorKind::BadVersion);
    f.payload.assign(decoded_.begin() + kHeaderSize, decoded_.begin() + static_cast<std::ptrdiff_t>(kHeaderSize + length));
    ++frames_;
    sink(std::move(f));
}

void FrameDecoder::feed(std::span<const std::uint8_t> bytes, const Sink& sink) {
    const std::uint8_t* p = bytes.data();
    const std::uint8_t* end = p + bytes.size();
    while (p < end) {
        const auto* zero = static_cast<const std::uint8_t*>(std::memchr(p, 0, static_cast<std::size_t>(end - p)));
        const std::uint8_t* stop = zero ? zero : end;
        const auto n = static_cast<std::size_t>(stop - p);
        if (!overlong_) {
            if (piece_.size() + n > kMaxEncodedFrame) {
                overlong_ = true;
                const std::size_t keep = piece_.size() < 64 ? std::min(n, 64 - piece_.size()) : 0;
                piece_.insert(piece_.end(), p, p + keep);
            } else {
                piece_.insert(piece_.end(), p, stop);
            }
        }
        offset_ += n;
        p = stop;
        if (zero) {
            finishPiece(sink);
            piece_.clear();
            overlong_ = false;
            ++p;
            ++offset_;
            pieceStart_ = offset_;
        }
    }
}

// ---- Messages --------------------------------------------------------------------------------

namespace {

template <class T>
Parsed<T> bad(const char* what, std::span<const std::uint8_t> p) {
    return PayloadError{std::string(what) + " payload of " + std::to_string(p.size()) + " bytes is malformed"};
}

}  // namespace

std::vector<std::uint8_t> HelloRequest::encode() const {
    std::vector<std::uint8_t> v;
    ByteWriter(v).put(minVersion).put(maxVersion).put(std::uint16_t{0});
    return v;
}

Parsed<HelloRequest> HelloRequest::decode(std::span<const std::uint8_t> p) {
    ByteReader r(p);
    HelloRequest m;
    m.minVersion = r.get<std::uint8_t>();
    m.maxVersion = r.get<std::uint8_t>();
    r.get<std::uint16_t>();
    if (!r.atEnd() || m.minVersion > m.maxVersion) return bad<HelloRequest>("HELLO", p);
    return m;
}

std::vector<std::uint8_t> HelloReply::encode() const {
    std::vector<std::uint8_t> v;
    ByteWriter w(v);
    w.put(version).put(static_cast<std::uint8_t>(heads.size())).put(std::uint16_t{0});
    w.putFixed(deviceId, kDeviceIdSize).putFixed(firmware, kFirmwareSize);
    for (const auto& h : heads) {
        w.put(h.head).put(h.flags).put(h.nativePoints).put(h.nativeSpacingUm).put(h.reserved);
        for (float f : h.offset) w.put(f);
        for (float f : h.rotation) w.put(f);
        w.put(h.rangeMin).put(h.rangeMax);
    }
    return v;
}

Parsed<HelloReply> HelloReply::decode(std::span<const std::uint8_t> p) {
    ByteReader r(p);
    HelloReply m;
    m.version = r.get<std::uint8_t>();
    const auto n = r.get<std::uint8_t>();
    r.get<std::uint16_t>();
    m.deviceId = r.getFixed(kDeviceIdSize);
    m.firmware = r.getFixed(kFirmwareSize);
    if (!r.ok() || r.remaining() != n * HeadCalibration::kSize) return bad<HelloReply>("HELLO reply", p);
    for (int i = 0; i < n; ++i) {
        HeadCalibration h;
        h.head = r.get<std::uint8_t>();
        h.flags = r.get<std::uint8_t>();
        h.nativePoints = r.get<std::uint16_t>();
        h.nativeSpacingUm = r.get<std::uint16_t>();
        h.reserved = r.get<std::uint16_t>();
        for (float& f : h.offset) f = r.get<float>();
        for (float& f : h.rotation) f = r.get<float>();
        h.rangeMin = r.get<float>();
        h.rangeMax = r.get<float>();
        m.heads.push_back(h);
    }
    if (!r.atEnd()) return bad<HelloReply>("HELLO reply", p);
    return m;
}

std::vector<std::uint8_t> ConfigMessage::encode() const {
    std::vector<std::uint8_t> v;
    ByteWriter(v).put(pitchUm).put(lateralStep).put(exposureUs).put(headMask).put(std::uint8_t{0}).put(std::uint16_t{0});
    return v;
}

Parsed<ConfigMessage> ConfigMessage::decode(std::span<const std::uint8_t> p) {
    ByteReader r(p);
    ConfigMessage m;
    m.pitchUm = r.get<std::uint32_t>();
    m.lateralStep = r.get<std::uint16_t>();
    m.exposureUs = r.get<std::uint16_t>();
    m.headMask = r.get<std::uint8_t>();
    r.get<std::uint8_t>();
    r.get<std::uint16_t>();
    if (!r.atEnd()) return bad<ConfigMessage>("CONFIG", p);
    return m;
}

std::vector<std::uint8_t> StreamMark::encode() const {
    std::vector<std::uint8_t> v;
    ByteWriter(v).put(nextSequence);
    return v;
}

Parsed<StreamMark> StreamMark::decode(std::span<const std::uint8_t> p) {
    ByteReader r(p);
    StreamMark m;
    m.nextSequence = r.get<std::uint32_t>();
    if (!r.atEnd()) return bad<StreamMark>("START/STOP reply", p);
    return m;
}

std::vector<std::uint8_t> ProfileMessage::encode() const {
    std::vector<std::uint8_t> v;
    v.reserve(kHeaderSize + 2 * ranges.size());
    ByteWriter w(v);
    w.put(head).put(flags).put(first).put(static_cast<std::uint16_t>(ranges.size())).put(total);
    w.put(encoderXUm).put(encoderYUm).put(timestampUs);
    for (auto r : ranges) w.put(r);
    return v;
}

Parsed<ProfileMessage> ProfileMessage::decode(std::span<const std::uint8_t> p) {
    ByteReader r(p);
    ProfileMessage m;
    m.head = r.get<std::uint8_t>();
    m.flags = r.get<std::uint8_t>();
    m.first = r.get<std::uint16_t>();
    const auto count = r.get<std::uint16_t>();
    m.total = r.get<std::uint16_t>();
    m.encoderXUm = r.get<std::int32_t>();
    m.encoderYUm = r.get<std::int32_t>();
    m.timestampUs = r.get<std::uint64_t>();
    if (!r.ok() || r.remaining() != 2u * count || m.head > 3 || std::uint32_t{m.first} + count > m.total)
        return bad<ProfileMessage>("PROFILE", p);
    m.ranges.resize(count);
    if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(m.ranges.data(), r.rest().data(), 2u * count);
    } else {
        for (auto& x : m.ranges) x = r.get<std::uint16_t>();
    }
    return m;
}

std::vector<std::uint8_t> HubHeartbeat::encode() const {
    std::vector<std::uint8_t> v;
    ByteWriter(v).put(static_cast<std::uint8_t>(state)).put(std::uint8_t{0}).put(std::uint16_t{0})
        .put(nextSequence).put(oldestSequence).put(timestampUs);
    return v;
}

Parsed<HubHeartbeat> HubHeartbeat::decode(std::span<const std::uint8_t> p) {
    ByteReader r(p);
    HubHeartbeat m;
    const auto s = r.get<std::uint8_t>();
    r.get<std::uint8_t>();
    r.get<std::uint16_t>();
    m.nextSequence = r.get<std::uint32_t>();
    m.oldestSequence = r.get<std::uint32_t>();
    m.timestampUs = r.get<std::uint64_t>();
    if (!r.atEnd() || s > 3) return bad<HubHeartbeat>("HEARTBEAT", p);
    m.state = static_cast<HubState>(s);
    return m;
}

std::vector<std::uint8_t> ResendRequest::encode() const {
    std::vector<std::uint8_t> v;
    ByteWriter(v).put(first).put(count).put(std::uint16_t{0});
    return v;
}

Parsed<ResendRequest> ResendRequest::decode(std::span<const std::uint8_t> p) {
    ByteReader r(p);
    ResendRequest m;
    m.first = r.get<std::uint32_t>();
    m.count = r.get<std::uint16_t>();
    r.get<std::uint16_t>();
    if (!r.atEnd() || m.count == 0 || m.count > kMaxCount) return bad<ResendRequest>("RESEND", p);
    return m;
}

const char* errorCodeName(ErrorCode c) noexcept {
    switch (c) {
        case ErrorCode::BadFrame: return "bad frame";
        case ErrorCode::UnsupportedVersion: return "unsupported protocol version";
        case ErrorCode::UnknownType: return "unknown message type";
        case ErrorCode::BadPayload: return "malformed payload";
        case ErrorCode::InvalidState: return "request not valid in this state";
        case ErrorCode::ResendUnavailable: return "frames no longer available for resend";
        case ErrorCode::HeadFault: return "head fault";
    }
    return "unknown error";
}

std::vector<std::uint8_t> ErrorMessage::encode() const {
    std::vector<std::uint8_t> v;
    ByteWriter w(v);
    w.put(static_cast<std::uint16_t>(code)).put(count).put(detail);
    const std::size_t n = std::min(text.size(), kMaxPayload - 8);
    w.putBytes(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), n));
    return v;
}

Parsed<ErrorMessage> ErrorMessage::decode(std::span<const std::uint8_t> p) {
    ByteReader r(p);
    ErrorMessage m;
    m.code = static_cast<ErrorCode>(r.get<std::uint16_t>());
    m.count = r.get<std::uint16_t>();
    m.detail = r.get<std::uint32_t>();
    if (!r.ok()) return bad<ErrorMessage>("ERROR", p);
    const auto rest = r.rest();
    m.text.assign(reinterpret_cast<const char*>(rest.data()), rest.size());
    return m;
}

}  // namespace lithoscan::acq
