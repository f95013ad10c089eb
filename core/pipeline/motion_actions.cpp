#include "pipeline/motion_actions.h"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <variant>

#include "acquisition/grbl_client.h"
#include "acquisition/transport.h"

namespace lithoscan::pipeline {
namespace {

using std::chrono::milliseconds;

// The controller after its reset, or why there is none: the step's common start.
struct Connected {
    std::unique_ptr<acq::Transport> link;
    std::unique_ptr<acq::GrblClient> grbl;
    MotionActionResult failed;  // ok == false and a message when the connection did not come up
};

Connected connectAfterReset(const MotionActionOptions& o) {
    Connected c;
    if (o.motionPort.empty()) {
        c.failed.message = "no motion port is chosen";
        return c;
    }
    auto opened = acq::openTransport(o.motionPort);
    if (auto* e = std::get_if<acq::OpenError>(&opened)) {
        c.failed.message = "the motion port cannot be opened: " + e->message;
        return c;
    }
    c.link = std::move(std::get<std::unique_ptr<acq::Transport>>(opened));
    acq::GrblOptions go;
    go.bannerTimeout = o.bannerTimeout;
    c.grbl = std::make_unique<acq::GrblClient>(*c.link, go);
    // connect() is a soft reset and its banner: what a critical alarm waits for.
    if (auto f = c.grbl->connect()) {
        c.failed.message = f.message;
        c.grbl.reset();
    }
    return c;
}

// The last report's state and pins, and words for where the gantry stands.
void describe(acq::GrblClient& grbl, MotionActionResult& r) {
    const auto st = grbl.queryStatus(milliseconds(1000));
    if (!st) return;
    r.grblState = acq::grblStateName(st->state);
    r.pins = st->pins;
    char b[160];
    std::snprintf(b, sizeof b, " The controller reports %s at machine position %.3f, %.3f.", r.grblState.c_str(), st->mpos[0], st->mpos[1]);
    r.message += b;
    for (const char c : st->pins)
        if (c == 'X' || c == 'Y' || c == 'Z') {
            r.message += " A limit switch is still pressed (Pn:" + st->pins +
                         "): with hard limits on, any move off it but homing raises ALARM:1 again; Home backs off it.";
            break;
        }
}

}  // namespace

MotionActionResult unlockController(const MotionActionOptions& options) {
    Connected c = connectAfterReset(options);
    if (!c.grbl) return c.failed;
    MotionActionResult r;
    if (auto f = c.grbl->unlock()) {
        r.message = "the motion controller did not unlock: " + f.message;
        return r;
    }
    r.ok = true;
    r.message = "Unlocked ($X) after a reset: the gantry may move, but its position is not trusted until it is homed.";
    describe(*c.grbl, r);
    return r;
}

MotionActionResult homeController(const MotionActionOptions& options) {
    Connected c = connectAfterReset(options);
    if (!c.grbl) return c.failed;
    MotionActionResult r;
    const auto settings = c.grbl->readSettings(milliseconds(3000));
    if (!settings) {
        r.message = "the motion controller did not list its settings ('$$') within 3 s";
        return r;
    }
    if (const auto it = settings->find(22); it == settings->end() || std::atof(it->second.c_str()) == 0) {
        r.message = "homing is disabled on the motion controller ($22=0), so it cannot home: enable it with $22=1 if the gantry "
                    "has limit switches; otherwise Unlock and place the carriage at the board's corner by hand";
        describe(*c.grbl, r);
        return r;
    }
    if (auto f = c.grbl->home(options.homingTimeout)) {
        r.message = "homing failed: " + f.message;
        describe(*c.grbl, r);
        return r;
    }
    r.ok = true;
    r.message = "Homed ($H): the gantry knows its position again.";
    describe(*c.grbl, r);
    return r;
}

}  // namespace lithoscan::pipeline
