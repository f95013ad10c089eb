// The curator's way out after a GRBL alarm (issue 16, "the scan page offers the way out"): the
// two steps GRBL 1.1 allows once a limit was hit or the controller was reset while moving. Both
// start with a soft reset (0x18, its banner), which is what a critical alarm (a hard or soft
// limit) waits for, and then:
//   - unlock: `$X` lifts the alarm lock; the position is not trusted until the next homing;
//   - home: `$H` (only with `$22=1`), which finds the position again; GRBL runs it from a pressed
//     switch too, backing off it by `$27`.
// Free functions over a port path, for the GUI's buttons and for the CLI alike; every wait is
// bounded, and a failure is a result in words, not an exception.
#pragma once

#include <chrono>
#include <string>

namespace lithoscan::pipeline {

struct MotionActionOptions {
    std::string motionPort;                             // the GRBL controller's port (a pty for the simulator)
    std::chrono::milliseconds bannerTimeout{3000};      // the reset's banner
    std::chrono::milliseconds homingTimeout{120000};    // a homing cycle over the whole travel
};

struct MotionActionResult {
    bool ok = false;
    std::string message;    // what was done and where the gantry is, or why not and what to do
    std::string grblState;  // the controller's state in its last report ("Idle", "Alarm", ...), or empty
    std::string pins;       // the last report's Pn: field (a pressed limit switch shows as X, Y or Z)
};

// Soft reset, then `$X`.
MotionActionResult unlockController(const MotionActionOptions& options);
// Soft reset, `$$` (is homing enabled?), then `$H` and a wait for Idle.
MotionActionResult homeController(const MotionActionOptions& options);

}  // namespace lithoscan::pipeline
