#include "gantry-sim/sim_hub.h"

#include <algorithm>
#include <cmath>

namespace lithoscan::sim {

using namespace lithoscan::acq;

HubSim::HubSim(ProfileCaster& caster, std::vector<HeadCalibration> reported, FaultOptions faults, Output out, Stall stall)
    : caster_(caster), reported_(std::move(reported)), faults_(faults), out_(std::move(out)), stall_(std::move(stall)),
      rng_(faults.seed) {}

void HubSim::send(std::uint8_t type, std::uint32_t seq, std::vector<std::uint8_t> payload, bool profile) {
    std::uniform_real_distribution<double> u(0, 1);
    if (profile && faults_.drop > 0 && u(rng_) < faults_.drop) return;
    if (profile && faults_.stall > 0 && u(rng_) < faults_.stall && stall_) stall_(faults_.stallMs);
    std::vector<std::uint8_t> wire;
    wire.push_back(0);  // ends any garbage the host holds (docs/protocol.md section 2)
    encodeFrame(Frame{version_, type, seq, std::move(payload)}, wire);
    const int copies = (profile && faults_.duplicate > 0 && u(rng_) < faults_.duplicate) ? 2 : 1;
    for (int c = 0; c < copies; ++c) {
        std::vector<std::uint8_t> w = wire;
        if (faults_.corrupt > 0)
            for (auto& b : w)
                if (u(rng_) < faults_.corrupt) b = static_cast<std::uint8_t>(b ^ (1u + rng_() % 255));
        out_(w);
    }
}

void HubSim::sendError(ErrorCode code, std::uint32_t seq, std::uint32_t detail, std::string text, std::uint16_t count) {
    send(static_cast<std::uint8_t>(MessageType::Error), seq, ErrorMessage{code, detail, count, std::move(text)}.encode());
}

void HubSim::linkDown() {
    state_ = HubState::Idle;
    decoder_.reset();
}

void HubSim::receive(const std::uint8_t* data, std::size_t n, double now) {
    now_ = now;
    decoder_.feed(std::span(data, n), [&](DecodeResult&& r) {
        if (auto* f = std::get_if<Frame>(&r)) {
            lastHeard_ = now;
            handle(*f, now);
        } else {
            const auto& e = std::get<DecodeError>(r);
            if (e.kind == DecodeErrorKind::BadVersion)
                sendError(ErrorCode::UnsupportedVersion, 0, (kMinProtocolVersion << 8) | kProtocolVersion,
                          "this hub speaks protocol versions 1..1");
            else if (state_ != HubState::Idle)
                sendError(ErrorCode::BadFrame, 0, static_cast<std::uint32_t>(e.streamOffset), e.message());
        }
    });
}

void HubSim::handle(const Frame& f, double now) {
    const auto type = f.baseType();
    const std::uint8_t replyType = static_cast<std::uint8_t>(f.type | kReplyFlag);
    if (f.isReply()) return;
    if (state_ == HubState::Idle && type != MessageType::Hello) {
        sendError(ErrorCode::InvalidState, f.sequence, f.type, "send HELLO first");
        return;
    }
    switch (type) {
        case MessageType::Hello: {
            auto req = HelloRequest::decode(f.payload);
            if (!parsedOk(req)) return sendError(ErrorCode::BadPayload, f.sequence, f.type, std::get<PayloadError>(req).message);
            const auto& h = std::get<HelloRequest>(req);
            if (h.minVersion > kProtocolVersion || h.maxVersion < kMinProtocolVersion)
                return sendError(ErrorCode::UnsupportedVersion, f.sequence, (kMinProtocolVersion << 8) | kProtocolVersion,
                                 "this hub speaks protocol versions 1..1");
            version_ = std::min<std::uint8_t>(h.maxVersion, kProtocolVersion);
            state_ = HubState::Ready;
            HelloReply rep;
            rep.version = version_;
            rep.deviceId = "LSHUB-SIM-0001";
            rep.firmware = "sim 1.0.0";
            rep.heads = reported_;
            send(replyType, f.sequence, rep.encode());
            lastBeat_ = -1;
            tick(now);
            return;
        }
        case MessageType::Config: {
            if (state_ == HubState::Streaming) return sendError(ErrorCode::InvalidState, f.sequence, f.type, "STOP before CONFIG");
            auto req = ConfigMessage::decode(f.payload);
            if (!parsedOk(req)) return sendError(ErrorCode::BadPayload, f.sequence, f.type, std::get<PayloadError>(req).message);
            config_ = std::get<ConfigMessage>(req);
            config_.pitchUm = std::clamp<std::uint32_t>(config_.pitchUm, 1, 100000);
            config_.lateralStep = std::clamp<std::uint16_t>(config_.lateralStep, 1, 64);
            while (kNativePoints % config_.lateralStep != 0) --config_.lateralStep;
            config_.headMask &= 0x0F;
            state_ = HubState::Configured;
            send(replyType, f.sequence, config_.encode());
            return;
        }
        case MessageType::Start:
            if (state_ == HubState::Ready) return sendError(ErrorCode::InvalidState, f.sequence, f.type, "CONFIG before START");
            state_ = HubState::Streaming;
            send(replyType, f.sequence, StreamMark{nextSeq_}.encode());
            return;
        case MessageType::Stop:
            if (state_ == HubState::Streaming) state_ = HubState::Configured;
            send(replyType, f.sequence, StreamMark{nextSeq_}.encode());
            return;
        case MessageType::Heartbeat:
            return;
        case MessageType::Resend: {
            auto req = ResendRequest::decode(f.payload);
            if (!parsedOk(req)) return sendError(ErrorCode::BadPayload, f.sequence, f.type, std::get<PayloadError>(req).message);
            const auto& r = std::get<ResendRequest>(req);
            const std::uint32_t oldest = ring_.empty() ? nextSeq_ : ring_.front().first;
            std::uint32_t goneFirst = 0;
            std::uint16_t gone = 0;
            for (std::uint32_t s = r.first; s != r.first + r.count; ++s) {
                if (s >= nextSeq_) break;
                if (s < oldest) {
                    if (gone == 0) goneFirst = s;
                    ++gone;
                    continue;
                }
                auto payload = ring_[s - oldest].second;
                payload[1] |= 1;  // retransmission flag
                send(static_cast<std::uint8_t>(MessageType::Profile), s, std::move(payload), true);
            }
            if (gone)
                sendError(ErrorCode::ResendUnavailable, f.sequence, goneFirst,
                          std::to_string(gone) + " profiles are no longer in the hub's ring buffer", gone);
            return;
        }
        default:
            sendError(ErrorCode::UnknownType, f.sequence, f.type, std::string("unknown message type ") + messageTypeName(f.type));
            return;
    }
}

void HubSim::emitProfiles(std::int64_t k, double y, double t) {
    const auto yUm = static_cast<std::int32_t>(std::lround(y * 1000));
    auto line = caster_.line(yUm, config_.pitchUm, config_.lateralStep);
    if (!line->covers(k)) return;
    for (int h = 0; h < 4; ++h) {
        if (!(config_.headMask & (1u << h))) continue;
        const std::uint16_t* r = line->profile(h, k);
        int first = 0, last = line->points - 1;
        while (first <= last && r[first] == 0) ++first;
        while (last >= first && r[last] == 0) --last;
        ProfileMessage p;
        p.head = static_cast<std::uint8_t>(h);
        p.total = static_cast<std::uint16_t>(line->points);
        p.first = static_cast<std::uint16_t>(first > last ? 0 : first);
        if (first <= last) p.ranges.assign(r + first, r + last + 1);
        p.encoderXUm = static_cast<std::int32_t>(k * static_cast<std::int64_t>(config_.pitchUm));
        p.encoderYUm = yUm;
        p.timestampUs = static_cast<std::uint64_t>(t * 1e6);
        auto payload = p.encode();
        const std::uint32_t seq = nextSeq_++;
        ring_.emplace_back(seq, payload);
        if (ring_.size() > faults_.ringSize) ring_.pop_front();
        ++profilesSent_;
        send(static_cast<std::uint8_t>(MessageType::Profile), seq, std::move(payload), true);
    }
}

void HubSim::onSegment(const MotionSegment& s) {
    if (state_ != HubState::Streaming || s.x0 == s.x1) return;
    const double pitch = config_.pitchUm * 1e-3;
    // Every trigger x = k * pitch crossed by the segment (the start point excluded, the end
    // included), in the order of travel.
    const double eps = 1e-9;
    if (s.x1 > s.x0) {
        for (auto k = static_cast<std::int64_t>(std::floor(s.x0 / pitch + eps)) + 1; k * pitch <= s.x1 + eps; ++k) {
            const double f = (k * pitch - s.x0) / (s.x1 - s.x0);
            emitProfiles(k, s.y0 + f * (s.y1 - s.y0), s.t1);
        }
    } else {
        for (auto k = static_cast<std::int64_t>(std::ceil(s.x0 / pitch - eps)) - 1; k * pitch >= s.x1 - eps; --k) {
            const double f = (k * pitch - s.x0) / (s.x1 - s.x0);
            emitProfiles(k, s.y0 + f * (s.y1 - s.y0), s.t1);
        }
    }
}

void HubSim::tick(double now) {
    now_ = now;
    if (state_ == HubState::Idle) return;
    if (state_ == HubState::Streaming && now - lastHeard_ > 3.0) state_ = HubState::Configured;  // host gone
    if (lastBeat_ < 0 || now - lastBeat_ >= 0.25) {
        lastBeat_ = now;
        HubHeartbeat b;
        b.state = state_;
        b.nextSequence = nextSeq_;
        b.oldestSequence = ring_.empty() ? nextSeq_ : ring_.front().first;
        b.timestampUs = static_cast<std::uint64_t>(now * 1e6);
        send(static_cast<std::uint8_t>(MessageType::Heartbeat), 0, b.encode());
    }
}

}  // namespace lithoscan::sim
