// Deadlines of the serial clients: every wait on a link is bounded (issue 5: nothing blocks
// the caller's thread forever), so each wait is given what is left of its deadline.
#pragma once

#include <chrono>

namespace lithoscan::acq {

// Time left until `deadline` on the steady clock, never negative.
inline std::chrono::milliseconds timeLeft(std::chrono::steady_clock::time_point deadline) {
    const auto d = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    return d.count() < 0 ? std::chrono::milliseconds(0) : d;
}

}  // namespace lithoscan::acq
