// A small deterministic random number generator for the synthetic data.
// The engine is xoshiro256** (Blackman and Vigna, "Scrambled linear pseudorandom number
// generators", ACM TOMS 2021), seeded through splitmix64 as its authors recommend. The
// distributions are written out here rather than taken from <random>, because the standard
// leaves std::uniform_real_distribution and friends implementation-defined: the same seed would
// give different tools with another standard library, and ground truth must be reproducible.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace lithoscan::synth {

// One step of splitmix64 (Steele, Lea, Flood 2014): a fast bijective 64-bit mixer.
constexpr std::uint64_t splitmix64(std::uint64_t& state) noexcept {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

// A seed derived from a parent seed and a stream index, so that artifact i of a scene or face f
// of a sampler has its own independent stream whatever order the work is done in.
constexpr std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) noexcept {
    std::uint64_t s = seed ^ (0xd1b54a32d192ed03ULL * (stream + 1));
    splitmix64(s);
    return splitmix64(s);
}

class Rng {
public:
    explicit constexpr Rng(std::uint64_t seed) noexcept {
        std::uint64_t s = seed;
        for (auto& word : s_) word = splitmix64(s);
    }

    // The next 64 random bits.
    constexpr std::uint64_t next() noexcept {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }

    // Uniform in [0, 1): the top 53 bits as a double, every value equally likely.
    double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    // Uniform in [lo, hi).
    double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
    // Uniform integer in [0, n) without modulo bias: draws in the incomplete last block of n
    // values are rejected; n > 0.
    std::uint64_t below(std::uint64_t n) noexcept {
        const std::uint64_t limit = (0 - n) % n;  // 2^64 mod n: the size of the incomplete block
        std::uint64_t x = next();
        while (x < limit) x = next();
        return x % n;
    }
    // Uniform integer in [lo, hi] (both included); lo <= hi.
    int between(int lo, int hi) noexcept {
        return lo + static_cast<int>(below(static_cast<std::uint64_t>(hi - lo) + 1));
    }
    bool chance(double p) noexcept { return uniform() < p; }
    // Standard normal by the Box-Muller transform (both values used, the second kept).
    double normal() noexcept {
        if (hasSpare_) {
            hasSpare_ = false;
            return spare_;
        }
        double u1 = uniform();
        while (u1 <= 0.0) u1 = uniform();
        const double u2 = uniform();
        const double radius = std::sqrt(-2.0 * std::log(u1));
        const double angle = 2.0 * std::numbers::pi * u2;
        spare_ = radius * std::sin(angle);
        hasSpare_ = true;
        return radius * std::cos(angle);
    }
    double normal(double mean, double sigma) noexcept { return mean + sigma * normal(); }

private:
    static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }

    std::uint64_t s_[4]{};
    double spare_ = 0.0;
    bool hasSpare_ = false;
};

}  // namespace lithoscan::synth
