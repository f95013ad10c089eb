// The simulator's sensor hub: the device side of docs/protocol.md (HELLO with the factory
// calibration, CONFIG, START/STOP, encoder-triggered PROFILE frames, HEARTBEAT, RESEND from an
// 8192-frame ring buffer, ERROR), with the fault injection of the simulator's command line:
// corrupted bytes, dropped and duplicated profiles, stalls.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "acquisition/hub_protocol.h"
#include "gantry-sim/sim_motion.h"
#include "gantry-sim/sim_optics.h"

namespace lithoscan::sim {

struct FaultOptions {
    double corrupt = 0;    // probability per byte sent by the hub of being changed
    double drop = 0;       // probability per PROFILE of not being sent (it stays in the ring)
    double duplicate = 0;  // probability per PROFILE of being sent twice
    double stall = 0;      // probability per PROFILE that the line stalls for stallMs
    int stallMs = 300;
    std::size_t ringSize = 8192;  // profiles kept for RESEND (docs/protocol.md: 8192)
    std::uint64_t seed = 99;
};

class HubSim {
public:
    using Output = std::function<void(const std::vector<std::uint8_t>&)>;
    using Stall = std::function<void(int ms)>;
    HubSim(ProfileCaster& caster, std::vector<acq::HeadCalibration> reported, FaultOptions faults, Output out, Stall stall);

    // `now`: wall-clock seconds (protocol timers run on the link's clock, not the simulated one).
    void receive(const std::uint8_t* data, std::size_t n, double now);
    // Encoder path from the motion controller: triggers profiles while streaming.
    void onSegment(const MotionSegment& s);
    // Periodic work (heartbeats, the host-silence watchdog); `now` in wall-clock seconds.
    void tick(double now);
    void linkDown();  // the host side went away: stop streaming, back to Idle

    std::uint32_t nextSequence() const { return nextSeq_; }
    std::uint64_t profilesSent() const { return profilesSent_; }

private:
    void handle(const acq::Frame& f, double now);
    void send(std::uint8_t type, std::uint32_t seq, std::vector<std::uint8_t> payload, bool profile = false);
    void sendError(acq::ErrorCode code, std::uint32_t seq, std::uint32_t detail, std::string text, std::uint16_t count = 0);
    void emitProfiles(std::int64_t k, double y, double t);

    ProfileCaster& caster_;
    std::vector<acq::HeadCalibration> reported_;
    FaultOptions faults_;
    Output out_;
    Stall stall_;
    acq::FrameDecoder decoder_;
    std::mt19937_64 rng_;
    acq::HubState state_ = acq::HubState::Idle;
    acq::ConfigMessage config_;
    std::uint8_t version_ = acq::kProtocolVersion;
    std::uint32_t nextSeq_ = 0;
    std::deque<std::pair<std::uint32_t, std::vector<std::uint8_t>>> ring_;  // seq, PROFILE payload
    double lastHeard_ = 0, lastBeat_ = 0, now_ = 0;
    std::uint64_t profilesSent_ = 0;
};

}  // namespace lithoscan::sim
