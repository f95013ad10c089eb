// The raster of a scan (seed paper section III: the arm moves in x and y, the four heads shift
// together): lines along x at fixed carriage y, stepped in y by the laser line's width minus an
// overlap, serpentine; on each line the hub triggers a profile at every x = k * pitch.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lithoscan::acq {

struct ScanRegion {
    double x0 = 0, y0 = 0, x1 = 1050, y1 = 550;  // board frame, mm
};

struct ScanLine {
    int index = 0;
    std::int32_t yUm = 0;              // carriage y
    std::int64_t kFirst = 0, kLast = 0;  // triggers x = k * pitch, inclusive
    bool forward = true;               // +x
};

struct PlanOptions {
    double pitch = 0.5;         // mm between profiles along x, and between samples across
    double lineWidth = 64.0;    // mm, the laser line (native points x native spacing)
    double overlap = 4.0;       // mm shared by neighbouring lines
    double xMargin = 25.0;      // mm beyond the region: the tilted heads see a tall object's top off-centre
    double travelMin = -40, travelMax = 1090;  // x the carriage can reach, mm
    double runup = 3.0;         // mm of travel before the first and after the last trigger
};

struct ScanPlan {
    ScanRegion region;
    double pitch = 0.5;
    std::uint32_t pitchUm = 500;
    std::uint16_t lateralStep = 5;   // native samples per profile sample
    std::uint8_t headMask = 0x0F;
    double runup = 3.0;
    std::vector<ScanLine> lines;

    std::size_t profilesPerLine(const ScanLine& l) const {
        return static_cast<std::size_t>(l.kLast - l.kFirst + 1) * static_cast<std::size_t>(__builtin_popcount(headMask));
    }
    std::size_t profilesExpected() const;
    std::string describe() const;  // "10 lines of 2301 triggers at 0.5 mm"
};

// Throws InvalidArgument for an empty region, one off the board, or a pitch that is not a
// multiple of the heads' native 0.1 mm spacing within 0.1..6.4 mm.
ScanPlan planRaster(const ScanRegion& region, const PlanOptions& options = {});

}  // namespace lithoscan::acq
