// GRBL 1.1's error and alarm codes (github.com/gnea/grbl/wiki/Grbl-v1.1-Interface, the tables
// error_codes_en_US.csv and alarm_codes_en_US.csv) in words a curator at the scanner can act on.
#include <string>

#include "acquisition/grbl_client.h"

namespace lithoscan::acq {

std::string grblErrorText(int code) {
    const char* t = nullptr;
    switch (code) {
        case 1: t = "the motion controller received a command word without its letter"; break;
        case 2: t = "the motion controller received a number it cannot read"; break;
        case 3: t = "the motion controller does not know this '$' command"; break;
        case 4: t = "the motion controller expected a positive value"; break;
        case 5: t = "homing is not enabled in the motion controller's settings ($22)"; break;
        case 6: t = "the step pulse setting is too short (must be at least 3 microseconds)"; break;
        case 7: t = "the motion controller's settings memory failed and was reset to defaults: check the settings"; break;
        case 8: t = "the motion controller is busy: wait until the gantry has stopped"; break;
        case 9: t = "the motion controller is locked by an alarm: home the gantry or unlock it"; break;
        case 10: t = "soft limits need homing to be enabled in the motion controller's settings"; break;
        case 11: t = "a command line was too long for the motion controller"; break;
        case 12: t = "a setting exceeds the motion controller's maximum step rate"; break;
        case 13: t = "the safety door is open: close it to continue"; break;
        case 14: t = "a startup line is too long for the motion controller's memory"; break;
        case 15: t = "the requested jog would leave the gantry's travel"; break;
        case 16: t = "the jog command is malformed"; break;
        case 17: t = "laser mode needs a PWM output on the motion controller"; break;
        case 20: t = "the motion controller does not support this G-code command"; break;
        case 21: t = "two commands of the same kind in one line"; break;
        case 22: t = "no feed rate was set for a move"; break;
        case 23: t = "a G-code command needs a whole number"; break;
        case 24: t = "two commands in one line both need axis words"; break;
        case 25: t = "a G-code word is repeated in one line"; break;
        case 26: t = "a move was sent without a target position"; break;
        case 27: t = "a line number is out of range"; break;
        case 28: t = "a G-code command misses its P or L value"; break;
        case 29: t = "an unsupported work coordinate system was requested"; break;
        case 30: t = "G53 needs a G0 or G1 move"; break;
        case 31: t = "axis words were sent while no motion mode is active"; break;
        case 32: t = "an arc has no axis words in its plane"; break;
        case 33: t = "a move has an invalid target"; break;
        case 34: t = "an arc's geometry cannot be computed"; break;
        case 35: t = "an arc misses its offset words"; break;
        case 36: t = "a line has words that no command uses"; break;
        case 37: t = "the tool length offset applies to another axis"; break;
        case 38: t = "the tool number is too large"; break;
        default: break;
    }
    if (!t) return "the motion controller reported error " + std::to_string(code);
    return std::string(t) + " (GRBL error " + std::to_string(code) + ")";
}

std::string grblAlarmText(int code) {
    const char* t = nullptr;
    switch (code) {
        case 1: t = "a limit switch was hit (hard limit): the gantry stopped at once and its position is lost. "
                    "Check that nothing blocks the arm, then home it again"; break;
        case 2: t = "a move would have left the gantry's travel (soft limit): the gantry stopped and kept its position. "
                    "Check the scan region against the gantry's travel"; break;
        case 3: t = "the motion controller was reset while moving; the position may be lost. Home the gantry again"; break;
        case 4: t = "probe failure: the probe was not in the expected state before probing"; break;
        case 5: t = "probe failure: the probe did not touch within its travel"; break;
        case 6: t = "homing failed: the controller was reset during homing"; break;
        case 7: t = "homing failed: the safety door was opened during homing"; break;
        case 8: t = "homing failed: the arm could not pull off a limit switch. Check the switches' wiring"; break;
        case 9: t = "homing failed: a limit switch was not found. Check the switches and that the arm can move"; break;
        case 10: t = "homing failed: the second switch of a dual axis was not found"; break;
        default: break;
    }
    if (!t) return "the motion controller raised alarm " + std::to_string(code);
    return std::string(t) + " (GRBL alarm " + std::to_string(code) + ")";
}

const char* grblAlarmName(int code) noexcept {
    switch (code) {
        case 1: return "hard limit";
        case 2: return "soft limit";
        case 3: return "reset while moving";
        case 4: case 5: return "probe failure";
        case 6: case 7: case 8: case 9: case 10: return "homing failure";
        default: return "alarm";
    }
}

bool grblAlarmIsCritical(int code) noexcept { return code == 1 || code == 2 || code == 10; }

const char* grblStateName(GrblState s) noexcept {
    switch (s) {
        case GrblState::Idle: return "Idle";
        case GrblState::Run: return "Run";
        case GrblState::Hold: return "Hold";
        case GrblState::Jog: return "Jog";
        case GrblState::Alarm: return "Alarm";
        case GrblState::Door: return "Door";
        case GrblState::Check: return "Check";
        case GrblState::Home: return "Home";
        case GrblState::Sleep: return "Sleep";
        default: return "Unknown";
    }
}

}  // namespace lithoscan::acq
