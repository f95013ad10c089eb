#include "processing/board_points.h"

#include <fstream>
#include <map>
#include <tuple>

#include <nlohmann/json.hpp>

#include "acquisition/byte_buffer.h"
#include "acquisition/journal.h"
#include "base/error.h"
#include "processing/head_calibration.h"

namespace lithoscan::proc {

double SessionInfo::lateralSpacing(int head) const {
    const auto& h = hello.heads.at(static_cast<std::size_t>(head));
    return h.nativeSpacingUm * 1e-3 * lateralStep;
}

HeadCalibrations SessionInfo::factory() const {
    HeadCalibrations c;
    for (int h = 0; h < kHeadCount; ++h) c[static_cast<std::size_t>(h)] = hello.heads.at(static_cast<std::size_t>(h));
    return c;
}

SessionInfo forEachSessionProfile(const std::filesystem::path& dir,
                                  const std::function<void(const SessionInfo&)>& onHello,
                                  const std::function<void(const acq::ProfileMessage&, std::uint32_t)>& visit) {
    SessionInfo info;
    info.dir = dir;
    const auto planPath = dir / "session.json";
    std::ifstream f(planPath);
    if (!f) throw IoError(planPath, "no scan session here (session.json is missing)");
    const auto plan = nlohmann::json::parse(f, nullptr, false);
    if (plan.is_discarded() || plan.value("format", "") != "lithoscan-scan-session")
        throw IoError(planPath, "not a Lithoscan scan session description");
    info.pitch = plan.value("pitch_mm", 0.5);
    info.lateralStep = plan.value("lateral_step", std::uint16_t{5});
    const auto pitchUm = static_cast<std::int64_t>(std::llround(info.pitch * 1000));

    const auto journal = acq::readJournal(dir / "journal.lsj");
    // The lines' carriage y first, so that each profile's neighbours are known when it is visited.
    for (const auto& e : journal.entries) {
        if (e.type != acq::JournalRecord::Profile) continue;
        acq::ByteReader rd(e.payload);
        const auto line = rd.get<std::uint32_t>();
        if (info.lineY.contains(line)) continue;
        auto p = acq::ProfileMessage::decode(rd.rest());
        if (acq::parsedOk(p)) info.lineY[line] = std::get<acq::ProfileMessage>(p).encoderYUm * 1e-3;
    }
    bool haveHello = false;
    std::map<std::tuple<std::uint32_t, std::int64_t, std::uint8_t>, bool> seen;
    for (const auto& e : journal.entries) {
        if (e.type == acq::JournalRecord::Header && !haveHello) {
            const auto j = nlohmann::json::parse(std::string(e.payload.begin(), e.payload.end()), nullptr, false);
            if (j.is_discarded() || !j.contains("hello_hex")) continue;
            const std::string hex = j["hello_hex"];
            std::vector<std::uint8_t> b;
            for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
                b.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
            auto h = acq::HelloReply::decode(b);
            if (acq::parsedOk(h) && std::get<acq::HelloReply>(h).heads.size() == kHeadCount) {
                info.hello = std::get<acq::HelloReply>(h);
                haveHello = true;
                if (onHello) onHello(info);
            }
        } else if (e.type == acq::JournalRecord::Profile && e.payload.size() > 4) {
            if (!haveHello) throw IoError(dir / "journal.lsj", "profiles before the hub's HELLO: the journal is damaged");
            acq::ByteReader rd(e.payload);
            const auto line = rd.get<std::uint32_t>();
            auto p = acq::ProfileMessage::decode(rd.rest());
            if (!acq::parsedOk(p)) continue;
            const auto& m = std::get<acq::ProfileMessage>(p);
            if (m.head >= kHeadCount) continue;
            const auto key = std::make_tuple(line, m.encoderXUm / pitchUm, m.head);
            if (!seen.emplace(key, true).second) {
                ++info.duplicates;
                continue;
            }
            ++info.profiles;
            visit(m, line);
        } else if (e.type == acq::JournalRecord::SessionDone) {
            info.complete = true;
        }
    }
    if (!haveHello) throw IoError(dir / "journal.lsj", "the journal holds no HELLO of the sensor hub");
    return info;
}

acq::LateralBand lineBand(const SessionInfo& info, std::uint32_t line, const acq::HeadGeometry& g) {
    acq::LateralBand band;
    band.acrossPerLateral = acq::acrossPerLateral(g);
    const auto self = info.lineY.find(line);
    if (self == info.lineY.end()) return band;
    const double y = self->second;
    for (const auto& [other, oy] : info.lineY) {
        if (other == line || std::abs(oy - y) < 1e-6) continue;
        if (oy > y) band.hi = std::min(band.hi, (oy - y) / 2);
        else band.lo = std::max(band.lo, (oy - y) / 2);
    }
    return band;
}

BoardSamples sessionSamples(const std::filesystem::path& dir, SessionInfo* infoOut) {
    BoardSamples out;
    std::array<double, kHeadCount> spacing{};
    const SessionInfo info = forEachSessionProfile(
        dir,
        [&](const SessionInfo& i) {
            for (int h = 0; h < kHeadCount; ++h) spacing[static_cast<std::size_t>(h)] = i.lateralSpacing(h);
        },
        [&](const acq::ProfileMessage& m, std::uint32_t) {
            auto& hs = out[m.head];
            for (std::size_t j = 0; j < m.ranges.size(); ++j) {
                if (m.ranges[j] == 0) continue;
                const int i = m.first + static_cast<int>(j);
                hs.s.emplace_back(m.encoderXUm * 1e-3, m.encoderYUm * 1e-3, acq::lateralOf(i, m.total, spacing[m.head]),
                                  m.ranges[j] * acq::kRangeUnit);
            }
        });
    if (infoOut) *infoOut = info;
    return out;
}

void appendPoints(const HeadSamples& samples, const acq::HeadGeometry& g, Head head, PointCloud& out) {
    const std::size_t base = out.size();
    if (!out.hasHeads()) out.enableHeads();
    out.resize(base + samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
        out.setPosition(base + i, samplePoint(g, samples.s[i]).cast<float>());
        out.setHead(base + i, head);
    }
}

PointCloud sessionBoardPoints(const std::filesystem::path& dir, const std::optional<HeadCalibrations>& calibration,
                              SessionInfo* infoOut, bool* usedStored) {
    std::optional<HeadCalibrations> cal = calibration;
    bool stored = false;
    if (!cal && std::filesystem::exists(dir / kCalibrationFile)) {
        cal = readCalibration(dir / kCalibrationFile);
        stored = true;
    }
    PointCloud cloud;
    cloud.enableHeads();
    std::array<acq::HeadGeometry, kHeadCount> g{};
    std::array<double, kHeadCount> spacing{};
    std::map<std::uint32_t, std::array<acq::LateralBand, kHeadCount>> bands;
    const SessionInfo info = forEachSessionProfile(
        dir,
        [&](const SessionInfo& i) {
            const HeadCalibrations use = cal ? *cal : i.factory();
            for (int h = 0; h < kHeadCount; ++h) {
                g[static_cast<std::size_t>(h)] = acq::geometryFromCalibration(use[static_cast<std::size_t>(h)]);
                spacing[static_cast<std::size_t>(h)] = i.lateralSpacing(h);
            }
            for (const auto& [line, y] : i.lineY)
                for (int h = 0; h < kHeadCount; ++h)
                    bands[line][static_cast<std::size_t>(h)] = lineBand(i, line, g[static_cast<std::size_t>(h)]);
        },
        [&](const acq::ProfileMessage& m, std::uint32_t line) {
            acq::profileToPoints(m, g[m.head], spacing[m.head], cloud, bands[line][m.head]);
        });
    if (infoOut) *infoOut = info;
    if (usedStored) *usedStored = stored;
    return cloud;
}

}  // namespace lithoscan::proc
