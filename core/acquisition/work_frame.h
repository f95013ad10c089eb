// The board's frame on a GRBL 1.1 controller (issue 16; DESIGN.md section 5). After homing GRBL's
// machine coordinates run from -max_travel ($130, $131) to 0 whichever way $23 homes (limits.c,
// HOMING_FORCE_SET_ORIGIN off), and the work frame is that plus G54 (kept in EEPROM by other
// programs) plus G92 (volatile). A scan plans in the board frame, so it needs the board's corner
// in machine coordinates, a work frame it sets itself, checked against the WCO GRBL reports,
// and every move within the travel before anything moves.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "acquisition/grbl_client.h"
#include "acquisition/scan_plan.h"

namespace lithoscan::acq {

// Why the plan's carriage moves (each line's run-up to run-out, every line's y) leave the
// travel, which is -inset .. max_travel - inset on the board; nullopt when they fit.
std::optional<std::string> travelProblem(const ScanPlan& plan, double travelX, double travelY, double inset);

// Makes the board frame the work frame: G21 G90 G54, then a G92 offset that puts the board's
// corner at machine position (x0, y0) (volatile: the G54 other programs keep is left alone),
// then waits, within `timeout`, for a status report carrying WCO (GRBL sends it after a change
// and every 10-30 reports) and checks it. A failure says which step went wrong; its kind is
// Disconnected for a lost link and Alarm when the controller raised one.
GrblFailure setBoardWorkFrame(GrblClient& grbl, double x0, double y0, std::chrono::milliseconds timeout);

}  // namespace lithoscan::acq
