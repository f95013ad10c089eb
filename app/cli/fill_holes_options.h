// The hole-filling flags shared by `fill-holes` and `reconstruct --fill-holes`, and the JSON of
// a HoleFillingReport (the columns of the seed paper's Table 2).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "repair/fill_holes.h"

namespace lithoscan::cli {

struct FillHolesFlags {
    std::size_t maxHoleEdges = repair::HoleFillingOptions{}.maxHoleEdges;
    int smooth = repair::HoleFillingOptions{}.smoothingIterations;
    bool fair = false;

    repair::HoleFillingOptions options() const {
        repair::HoleFillingOptions o;
        o.maxHoleEdges = maxHoleEdges;
        o.smoothingIterations = smooth;
        o.fair = fair;
        return o;
    }
};

// `prefixed`: inside `reconstruct`, where the flags only matter with --fill-holes.
inline void addFillHolesFlags(CLI::App& cmd, FillHolesFlags& f, bool prefixed) {
    const std::string what = prefixed ? " (with --fill-holes)" : "";
    cmd.add_option("--max-hole-edges", f.maxHoleEdges,
                   "Leave holes with more border edges than this open, e.g. an unscanned underside (0: fill all)" + what)
        ->capture_default_str();
    cmd.add_option("--smooth", f.smooth, "Laplacian smoothing steps on the new points, border fixed" + what)
        ->check(CLI::Range(0, 1000))
        ->capture_default_str();
    cmd.add_flag("--fair", f.fair, "Fair the patches so that they meet their surroundings smoothly" + what);
}

inline nlohmann::json fillReportToJson(const repair::HoleFillingReport& r) {
    nlohmann::json open = nlohmann::json::array();
    for (const auto& h : r.leftOpen)
        open.push_back({{"edges", h.edges},
                        {"perimeter_mm", h.perimeter},
                        {"diameter_mm", h.diameter},
                        {"rounds", h.rounds},
                        {"open_loops", h.openLoops},
                        {"open_edges", h.openEdges},
                        {"given_up", h.gaveUp},
                        {"reason", h.reason}});
    return {
        {"holes_found", r.holesFound},
        {"holes_filled", r.holesFilled},
        {"holes_too_large", r.holesTooLarge},
        {"holes_left_open", r.holesLeftOpen},
        {"holes_given_up", r.holesGivenUp},
        {"left_open", open},
        {"nested_loops", r.nestedLoops},
        {"band_loops", r.bandLoops},
        {"new_points", r.newPoints},
        {"new_triangles", r.newTriangles},
        {"seconds", r.seconds},
    };
}

}  // namespace lithoscan::cli
