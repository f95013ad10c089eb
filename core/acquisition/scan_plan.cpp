#include "acquisition/scan_plan.h"

#include <cmath>
#include <cstdio>

#include "acquisition/head_model.h"
#include "base/error.h"

namespace lithoscan::acq {

std::size_t ScanPlan::profilesExpected() const {
    std::size_t n = 0;
    for (const auto& l : lines) n += profilesPerLine(l);
    return n;
}

std::string ScanPlan::describe() const {
    const auto triggers = lines.empty() ? 0 : lines.front().kLast - lines.front().kFirst + 1;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%zu lines of %lld triggers at %.3g mm (%zu profiles)", lines.size(),
                  static_cast<long long>(triggers), pitch, profilesExpected());
    return buf;
}

ScanPlan planRaster(const ScanRegion& r, const PlanOptions& o) {
    if (!(r.x1 > r.x0 && r.y1 > r.y0)) throw InvalidArgument("the scan region is empty (it needs X0 < X1 and Y0 < Y1)");
    if (r.x0 < -1 || r.y0 < -1 || r.x1 > 1051 || r.y1 > 551)
        throw InvalidArgument("the scan region leaves the 1050 x 550 mm board");
    const double native = kNativeSpacingUm * 1e-3;
    const long step = std::lround(o.pitch / native);
    if (step < 1 || step > 64 || std::abs(step * native - o.pitch) > 1e-6 || kNativePoints % step != 0)
        throw InvalidArgument("the pitch must be 0.1, 0.2, 0.4, 0.5, 0.8, 1.0, 1.6, 2.0, 3.2 or 6.4 mm "
                              "(a divisor of the heads' 640 samples at 0.1 mm)");
    ScanPlan p;
    p.region = r;
    p.pitch = o.pitch;
    p.pitchUm = static_cast<std::uint32_t>(std::lround(o.pitch * 1000));
    p.lateralStep = static_cast<std::uint16_t>(step);
    p.runup = o.runup;
    const double stepY = o.lineWidth - o.overlap;
    const int n = std::max(1, static_cast<int>(std::ceil((r.y1 - r.y0) / stepY - 1e-9)));
    const double xa = std::max(o.travelMin + o.runup, r.x0 - o.xMargin);
    const double xb = std::min(o.travelMax - o.runup, r.x1 + o.xMargin);
    const auto kFirst = static_cast<std::int64_t>(std::ceil(xa / o.pitch - 1e-9));
    const auto kLast = static_cast<std::int64_t>(std::floor(xb / o.pitch + 1e-9));
    for (int j = 0; j < n; ++j) {
        ScanLine l;
        l.index = j;
        l.yUm = static_cast<std::int32_t>(std::lround((r.y0 + stepY / 2 + j * stepY) * 1000));
        l.kFirst = kFirst;
        l.kLast = kLast;
        l.forward = j % 2 == 0;
        p.lines.push_back(l);
    }
    return p;
}

}  // namespace lithoscan::acq
