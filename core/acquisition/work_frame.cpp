#include "acquisition/work_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "acquisition/deadline.h"

namespace lithoscan::acq {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

GrblFailure refused(GrblClient& grbl, const std::string& line, const GrblReply& r) {
    if (grbl.failure()) return grbl.failure();
    if (grbl.alarm()) return {GrblFailure::Kind::Alarm, grblAlarmText(*grbl.alarm())};
    return {GrblFailure::Kind::Error, "motion controller refused '" + line + "': " + r.message};
}

}  // namespace

std::optional<std::string> travelProblem(const ScanPlan& plan, double travelX, double travelY, double inset) {
    if (plan.lines.empty()) return std::nullopt;
    const auto& first = plan.lines.front();
    const double xLo = static_cast<double>(first.kFirst) * plan.pitch - plan.runup;
    const double xHi = static_cast<double>(first.kLast) * plan.pitch + plan.runup;
    double yLo = 1e300, yHi = -1e300;
    for (const auto& l : plan.lines) {
        yLo = std::min(yLo, l.yUm * 1e-3);
        yHi = std::max(yHi, l.yUm * 1e-3);
    }
    const double tx0 = -inset, tx1 = travelX - inset, ty0 = -inset, ty1 = travelY - inset;
    if (xLo >= tx0 - 1e-6 && xHi <= tx1 + 1e-6 && yLo >= ty0 - 1e-6 && yHi <= ty1 + 1e-6) return std::nullopt;
    char b[400];
    std::snprintf(b, sizeof b,
                  "the scan region does not fit the gantry's travel: its lines need x %.1f..%.1f mm and y %.1f..%.1f mm on the board, "
                  "but the controller's travel ($130=%.1f, $131=%.1f mm) covers x %.1f..%.1f and y %.1f..%.1f. "
                  "Choose a --region within it; nothing was moved",
                  xLo, xHi, yLo, yHi, travelX, travelY, tx0, tx1, ty0, ty1);
    return std::string(b);
}

GrblFailure setBoardWorkFrame(GrblClient& grbl, double x0, double y0, milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    const auto here = grbl.queryStatus(std::min(timeLeft(deadline), milliseconds(1000)));
    if (!here) return grbl.failure() ? grbl.failure() : GrblFailure{GrblFailure::Kind::Timeout, "motion controller: no status report"};
    char g92[96];
    std::snprintf(g92, sizeof g92, "G92 X%.3f Y%.3f", here->mpos[0] - x0, here->mpos[1] - y0);
    for (const std::string& line : {std::string("G21 G90 G54"), std::string(g92)}) {
        const auto r = grbl.command(line, std::max(milliseconds(1), std::min(timeLeft(deadline), milliseconds(2000))));
        if (!r.ok) return refused(grbl, line, r);
    }
    std::optional<GrblStatus> st;
    while (Clock::now() < deadline) {
        st = grbl.queryStatus(std::min(timeLeft(deadline), milliseconds(500)));
        if (grbl.failure()) return grbl.failure();
        if (st && st->wcoInReport) break;
        std::this_thread::sleep_for(milliseconds(50));
    }
    if (!st || !st->wcoInReport)
        return {GrblFailure::Kind::Timeout, "motion controller: no status report with its work offset (WCO) within " +
                                                std::to_string(timeout.count()) + " ms, so the work frame cannot be checked"};
    if (std::abs(st->wco[0] - x0) > 0.01 || std::abs(st->wco[1] - y0) > 0.01) {
        char b[200];
        std::snprintf(b, sizeof b, "motion controller: the work frame did not take: it reports WCO %.3f, %.3f instead of %.3f, %.3f",
                      st->wco[0], st->wco[1], x0, y0);
        return {GrblFailure::Kind::Error, b};
    }
    return {};
}

}  // namespace lithoscan::acq
