// Sensor-hub frame decoder throughput (issue 5: at least 50 MB/s, far above the 11.5 kB/s of a
// 115200 baud line or the few MB/s of a USB CDC link). The stream is realistic: PROFILE frames
// of 128 ranges (0.5 mm lateral steps over a 64 mm line, many zeros where the glass gives no
// return), decoded and their payloads parsed into ProfileMessage, as the sensor client does.
// Timings are printed with the ratio to 50 MB/s, never checked: benchmarks are not tests.
#include <chrono>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "acquisition/hub_protocol.h"

namespace {

using namespace lithoscan::acq;

constexpr double kAnchorMBps = 50.0;

std::vector<std::uint8_t> makeStream(std::size_t ranges, double noReturn) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<std::uint8_t> wire;
    for (std::uint32_t s = 0; wire.size() < (32u << 20); ++s) {
        ProfileMessage p;
        p.head = static_cast<std::uint8_t>(s % 4);
        p.total = static_cast<std::uint16_t>(ranges);
        p.encoderXUm = static_cast<std::int32_t>(s / 4 * 500);
        p.encoderYUm = 32000;
        p.timestampUs = s * 2500ull;
        p.ranges.resize(ranges);
        for (auto& r : p.ranges) r = u(rng) < noReturn ? 0 : static_cast<std::uint16_t>(9000 + rng() % 2000);
        encodeFrame(Frame{kProtocolVersion, static_cast<std::uint8_t>(MessageType::Profile), s, p.encode()}, wire);
    }
    return wire;
}

void decode(benchmark::State& state, std::size_t ranges, double noReturn, std::size_t readSize) {
    const auto wire = makeStream(ranges, noReturn);
    std::uint64_t frames = 0, points = 0;
    double seconds = 0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        FrameDecoder d;
        auto sink = [&](DecodeResult&& r) {
            if (auto* f = std::get_if<Frame>(&r)) {
                auto p = ProfileMessage::decode(f->payload);
                if (auto* m = std::get_if<ProfileMessage>(&p)) points += m->ranges.size();
                ++frames;
            }
        };
        for (std::size_t i = 0; i < wire.size(); i += readSize)
            d.feed(std::span(wire).subspan(i, std::min(readSize, wire.size() - i)), sink);
        benchmark::DoNotOptimize(points);
        seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(wire.size() * state.iterations()));
    // Wall-clock figures (the machine may be shared: CPU time would flatter them).
    const double mbps = static_cast<double>(wire.size()) * static_cast<double>(state.iterations()) / seconds / 1e6;
    state.counters["wall_MBps"] = mbps;
    state.counters["ratio_to_50MBps"] = mbps / kAnchorMBps;
    state.counters["frames_per_s"] = static_cast<double>(frames) / seconds;
}

}  // namespace

// Read sizes: 4 kB as a pty read returns them, 256 bytes as a slow USB adapter does.
BENCHMARK_CAPTURE(decode, profile128_zeros30_read4k, 128, 0.3, 4096)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(decode, profile128_zeros30_read256, 128, 0.3, 256)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(decode, profile640_zeros80_read4k, 640, 0.8, 4096)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(decode, profile640_nozeros_read4k, 640, 0.0, 4096)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
