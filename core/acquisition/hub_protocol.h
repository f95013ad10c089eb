// The sensor-hub protocol of Lithoscan (DESIGN.md section 5), specified in docs/protocol.md:
// COBS-framed packets {version, type, sequence, length, payload, CRC-32}, the messages HELLO,
// CONFIG, START, STOP, PROFILE, HEARTBEAT, RESEND and ERROR, and a streaming decoder that
// turns a byte stream into frames or errors as values (a noisy line is expected, not
// exceptional). All multi-byte fields are little-endian.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "acquisition/cobs.h"

namespace lithoscan::acq {

inline constexpr std::uint8_t kProtocolVersion = 1;      // the version this code speaks
inline constexpr std::uint8_t kMinProtocolVersion = 1;   // the oldest it still accepts
inline constexpr std::size_t kHeaderSize = 8;            // version, type, sequence, length
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kMaxPayload = 4096;
inline constexpr std::size_t kMaxPacket = kHeaderSize + kMaxPayload + kCrcSize;
inline constexpr std::size_t kMaxEncodedFrame = cobsMaxEncodedSize(kMaxPacket);  // without 0x00

enum class MessageType : std::uint8_t {
    Hello = 0x01,
    Config = 0x02,
    Start = 0x03,
    Stop = 0x04,
    Profile = 0x05,
    Heartbeat = 0x06,
    Resend = 0x07,
    Error = 0x08,
};
// Set in the type byte of the hub's answer to a request (HELLO, CONFIG, START, STOP).
inline constexpr std::uint8_t kReplyFlag = 0x80;

const char* messageTypeName(std::uint8_t type) noexcept;  // "HELLO", "CONFIG reply", "0x42"

// One decoded packet. `type` is the raw type byte (reply flag included).
struct Frame {
    std::uint8_t version = kProtocolVersion;
    std::uint8_t type = 0;
    std::uint32_t sequence = 0;
    std::vector<std::uint8_t> payload;

    bool isReply() const noexcept { return (type & kReplyFlag) != 0; }
    MessageType baseType() const noexcept { return static_cast<MessageType>(type & ~kReplyFlag); }
    bool is(MessageType t, bool reply = false) const noexcept {
        return type == (static_cast<std::uint8_t>(t) | (reply ? kReplyFlag : 0));
    }
};

// Appends the wire form of a packet (COBS encoding and the 0x00 delimiter) to `out`.
// Throws InvalidArgument when the payload exceeds kMaxPayload.
void encodeFrame(const Frame& frame, std::vector<std::uint8_t>& out);
std::vector<std::uint8_t> encodeFrame(const Frame& frame);
// The packet before COBS (header, payload, CRC), for the spec's examples and the tests.
std::vector<std::uint8_t> packFrame(const Frame& frame);

// Why bytes between two delimiters were not a frame.
enum class DecodeErrorKind : std::uint8_t {
    BadCobs,         // a zero inside the encoding or a code byte past the end
    TooShort,        // fewer than header + CRC bytes
    TooLong,         // no delimiter within kMaxEncodedFrame bytes: discarded up to the next one
    BadLength,       // the header's length disagrees with the packet's size
    BadCrc,          // CRC-32 mismatch
    BadVersion,      // a version this code does not speak (frame is still returned in `frame`)
};
const char* decodeErrorName(DecodeErrorKind k) noexcept;

struct DecodeError {
    DecodeErrorKind kind = DecodeErrorKind::BadCobs;
    std::uint64_t streamOffset = 0;     // byte offset in the stream where the bad frame began
    std::vector<std::uint8_t> bytes;    // the raw bytes (at most 64 kept), for reports
    std::string message() const;        // "bad CRC in the frame at byte 1234 (0a 41 ...)"
};

using DecodeResult = std::variant<Frame, DecodeError>;

// Splits a byte stream at 0x00 delimiters and decodes each piece. Empty pieces (two zeros in a
// row, the idle fill of a line) are skipped. Any byte sequence is accepted: garbage becomes
// DecodeError values, and the decoder resynchronises on the next delimiter.
class FrameDecoder {
public:
    using Sink = std::function<void(DecodeResult&&)>;

    void feed(std::span<const std::uint8_t> bytes, const Sink& sink);
    void reset();  // drops a partial frame (after a reconnect)

    std::uint64_t bytesSeen() const noexcept { return offset_; }
    std::uint64_t framesDecoded() const noexcept { return frames_; }
    std::uint64_t errors() const noexcept { return errors_; }

private:
    void finishPiece(const Sink& sink);

    std::vector<std::uint8_t> piece_;    // encoded bytes since the last delimiter
    std::vector<std::uint8_t> decoded_;
    std::uint64_t offset_ = 0;           // bytes fed so far
    std::uint64_t pieceStart_ = 0;
    bool overlong_ = false;
    std::uint64_t frames_ = 0, errors_ = 0;
};

// ---- Messages (payload layouts in docs/protocol.md section 5) -------------------------------

// A payload that does not match its message's layout.
struct PayloadError {
    std::string message;
};
template <class T>
using Parsed = std::variant<T, PayloadError>;

template <class T>
bool parsedOk(const Parsed<T>& p) noexcept { return std::holds_alternative<T>(p); }

inline constexpr std::size_t kDeviceIdSize = 16;
inline constexpr std::size_t kFirmwareSize = 16;

// HELLO request (host to hub): the range of versions the host speaks.
struct HelloRequest {
    std::uint8_t minVersion = kMinProtocolVersion;
    std::uint8_t maxVersion = kProtocolVersion;
    std::vector<std::uint8_t> encode() const;
    static Parsed<HelloRequest> decode(std::span<const std::uint8_t> p);
};

// One head's factory calibration: its pose relative to the carriage's encoder position.
// The nominal orientation is docs/protocol.md section 6; `rotation` is a small rotation vector
// (radians, board axes) applied to it; `offset` places the head's origin (range 0, lateral 0).
struct HeadCalibration {
    std::uint8_t head = 0;              // 0..3 = A..D
    std::uint8_t flags = 0;             // bit 0: looks through the glass
    std::uint16_t nativePoints = 640;   // samples across the line at full resolution
    std::uint16_t nativeSpacingUm = 100;  // lateral spacing of those samples, micrometres
    std::uint16_t reserved = 0;
    std::array<float, 3> offset{0, 0, 0};     // mm
    std::array<float, 3> rotation{0, 0, 0};   // rad
    float rangeMin = 0, rangeMax = 0;         // mm along the laser, the measuring window

    static constexpr std::size_t kSize = 40;
    bool underGlass() const noexcept { return (flags & 1u) != 0; }
};

// HELLO reply (hub to host).
struct HelloReply {
    std::uint8_t version = kProtocolVersion;   // the version chosen for this link
    std::string deviceId;                      // at most 16 bytes, e.g. "LSHUB-SIM-0001"
    std::string firmware;                      // at most 16 bytes, e.g. "sim 1.0.0"
    std::vector<HeadCalibration> heads;        // one per head, in head order
    std::vector<std::uint8_t> encode() const;
    static Parsed<HelloReply> decode(std::span<const std::uint8_t> p);
};

// CONFIG request and reply (the reply carries what the hub applied).
struct ConfigMessage {
    std::uint32_t pitchUm = 500;      // encoder travel along x between two profiles
    std::uint16_t lateralStep = 5;    // native samples per output sample (1..64)
    std::uint16_t exposureUs = 200;
    std::uint8_t headMask = 0x0F;     // bit h: head h streams
    std::vector<std::uint8_t> encode() const;
    static Parsed<ConfigMessage> decode(std::span<const std::uint8_t> p);
};

// START reply and STOP reply: the stream sequence of the next PROFILE to be sent.
struct StreamMark {
    std::uint32_t nextSequence = 0;
    std::vector<std::uint8_t> encode() const;
    static Parsed<StreamMark> decode(std::span<const std::uint8_t> p);
};

// PROFILE (hub to host); the frame's header sequence is the stream sequence.
struct ProfileMessage {
    std::uint8_t head = 0;
    std::uint8_t flags = 0;          // bit 0: a retransmission (RESEND)
    std::uint16_t first = 0;         // index of ranges[0] in the whole profile
    std::uint16_t total = 0;         // samples in the whole profile
    std::int32_t encoderXUm = 0;     // carriage position when the profile was triggered
    std::int32_t encoderYUm = 0;
    std::uint64_t timestampUs = 0;   // hub clock
    std::vector<std::uint16_t> ranges;  // 0.01 mm along the laser; 0 = no return
    static constexpr std::size_t kHeaderSize = 24;
    static constexpr std::size_t kMaxRanges = (kMaxPayload - kHeaderSize) / 2;
    std::vector<std::uint8_t> encode() const;
    static Parsed<ProfileMessage> decode(std::span<const std::uint8_t> p);
};

enum class HubState : std::uint8_t { Idle = 0, Ready = 1, Configured = 2, Streaming = 3 };

// HEARTBEAT from the hub (every 250 ms once a HELLO was answered). The host's HEARTBEAT is empty.
struct HubHeartbeat {
    HubState state = HubState::Idle;
    std::uint32_t nextSequence = 0;     // one past the last PROFILE sent
    std::uint32_t oldestSequence = 0;   // oldest PROFILE the ring buffer can still resend
    std::uint64_t timestampUs = 0;
    std::vector<std::uint8_t> encode() const;
    static Parsed<HubHeartbeat> decode(std::span<const std::uint8_t> p);
};

// RESEND request: profiles [first, first + count).
struct ResendRequest {
    std::uint32_t first = 0;
    std::uint16_t count = 0;
    static constexpr std::uint16_t kMaxCount = 512;
    std::vector<std::uint8_t> encode() const;
    static Parsed<ResendRequest> decode(std::span<const std::uint8_t> p);
};

enum class ErrorCode : std::uint16_t {
    BadFrame = 1,            // the receiver could not decode a frame (detail: stream offset)
    UnsupportedVersion = 2,  // detail: lowest version << 8 | highest version spoken
    UnknownType = 3,         // detail: the type byte
    BadPayload = 4,          // detail: the type byte
    InvalidState = 5,        // e.g. START before CONFIG (detail: the type byte)
    ResendUnavailable = 6,   // detail: first sequence no longer in the ring; text says how many
    HeadFault = 7,           // detail: head index
};
const char* errorCodeName(ErrorCode c) noexcept;

struct ErrorMessage {
    ErrorCode code = ErrorCode::BadFrame;
    std::uint32_t detail = 0;
    std::uint16_t count = 0;   // ResendUnavailable: how many sequences from `detail` are gone
    std::string text;          // UTF-8, for people
    std::vector<std::uint8_t> encode() const;
    static Parsed<ErrorMessage> decode(std::span<const std::uint8_t> p);
};

}  // namespace lithoscan::acq
