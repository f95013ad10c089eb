// Profiles to points (seed paper section III; docs/protocol.md section 6): the session folder's
// journal read back by place (line, trigger, head; duplicates dropped as the scan session does),
// and each head's profiles turned into board coordinates (millimetres, the glass board's frame)
// with a calibration: the hub's factory calibration, or the one the calibration stage stored
// in the session folder (head_calibration.h).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "acquisition/head_model.h"
#include "acquisition/hub_protocol.h"
#include "geometry/point_cloud.h"

namespace lithoscan::proc {

using HeadCalibrations = std::array<acq::HeadCalibration, kHeadCount>;

struct SessionInfo {
    std::filesystem::path dir;
    acq::HelloReply hello;           // the hub's factory calibration is hello.heads
    double pitch = 0.5;              // mm between profiles along x
    std::uint16_t lateralStep = 5;   // native samples per profile sample
    std::size_t profiles = 0, duplicates = 0;
    bool complete = false;           // the journal ends with SessionDone
    std::map<std::uint32_t, double> lineY;  // carriage y (mm) of every scan line in the journal

    double lateralSpacing(int head) const;  // mm between the samples of a profile
    HeadCalibrations factory() const;
};

// Reads session.json and the journal of a session folder, calls onHello once the hub's HELLO
// is read (before any profile; info.lineY is complete then), then visit once per kept profile
// (first occurrence of each place, in journal order) with its scan line. Throws IoError for a
// folder that holds no session or a journal without the hub's HELLO.
SessionInfo forEachSessionProfile(const std::filesystem::path& sessionDir,
                                  const std::function<void(const SessionInfo&)>& onHello,
                                  const std::function<void(const acq::ProfileMessage&, std::uint32_t line)>& visit);

// What of line `line`'s profiles of a head with geometry `g` is kept: neighbouring lines
// overlap by a few mm, so each line keeps the strip up to the middle between its centre and its
// neighbours' (a line with no neighbour on a side keeps all of that side).
acq::LateralBand lineBand(const SessionInfo& info, std::uint32_t line, const acq::HeadGeometry& g);

// Every sample of one head as the hub measured it: carriage (X, Y), lateral coordinate u along
// the laser line, range r along the laser (mm). p = (X, Y, 0) + origin + u * lateral + r * laser.
struct HeadSamples {
    std::vector<Eigen::Vector4d> s;  // (X, Y, u, r)
    std::size_t size() const noexcept { return s.size(); }
};
using BoardSamples = std::array<HeadSamples, kHeadCount>;

BoardSamples sessionSamples(const std::filesystem::path& sessionDir, SessionInfo* info = nullptr);

inline Eigen::Vector3d samplePoint(const acq::HeadGeometry& g, const Eigen::Vector4d& s) {
    return Eigen::Vector3d(s[0], s[1], 0) + g.origin + s[2] * g.lateral + s[3] * g.laser;
}

// The board's points of every head with the given calibration (with head ids), ordered by place;
// the strips that neighbouring lines share are kept once (lineBand).
// `calibration` empty: the one stored in the session folder (calibration.json) when there is
// one, else the hub's factory calibration; `usedStored` says which.
PointCloud sessionBoardPoints(const std::filesystem::path& sessionDir, const std::optional<HeadCalibrations>& calibration = {},
                              SessionInfo* info = nullptr, bool* usedStored = nullptr);

// Samples to points of one head.
void appendPoints(const HeadSamples& samples, const acq::HeadGeometry& g, Head head, PointCloud& out);

}  // namespace lithoscan::proc
