#include "synthetic/tool_types.h"

#include <array>
#include <cctype>

namespace lithoscan::synth {
namespace {

constexpr std::array<ToolType, 6> kAll = {ToolType::Arrowhead, ToolType::Knife,   ToolType::Scraper,
                                          ToolType::Chopper,   ToolType::Handaxe, ToolType::PotFragment};

// Natural lengths from typical museum collections; the edge-angle ranges are the usual
// classes of lithic analysis: acute cutting edges for points and blades, semi-abrupt to
// abrupt retouch for scrapers and choppers, intermediate for bifaces.
constexpr std::array<ToolTypeTraits, 6> kTraits = {{
    {15.0, 60.0, 25.0, 45.0, true, true},     // arrowhead
    {40.0, 150.0, 25.0, 40.0, true, false},   // knife
    {20.0, 80.0, 60.0, 90.0, true, false},    // scraper
    {50.0, 150.0, 60.0, 90.0, true, false},   // chopper
    {60.0, 150.0, 45.0, 70.0, true, true},    // handaxe
    {20.0, 120.0, 180.0, 180.0, false, false},  // pot fragment: rounded rim everywhere
}};

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) {
            return false;
        }
    }
    return true;
}

}  // namespace

std::span<const ToolType> allToolTypes() noexcept { return kAll; }

const char* toolTypeName(ToolType type) noexcept {
    switch (type) {
        case ToolType::Arrowhead: return "arrowhead";
        case ToolType::Knife: return "knife";
        case ToolType::Scraper: return "scraper";
        case ToolType::Chopper: return "chopper";
        case ToolType::Handaxe: return "handaxe";
        case ToolType::PotFragment: return "pot-fragment";
    }
    return "unknown";
}

std::optional<ToolType> parseToolType(std::string_view name) noexcept {
    for (ToolType t : kAll) {
        if (equalsIgnoreCase(name, toolTypeName(t))) return t;
    }
    if (equalsIgnoreCase(name, "blade")) return ToolType::Knife;
    if (equalsIgnoreCase(name, "pot")) return ToolType::PotFragment;
    return std::nullopt;
}

std::string toolTypeList() {
    std::string list;
    for (ToolType t : kAll) {
        if (!list.empty()) list += ", ";
        list += toolTypeName(t);
    }
    return list;
}

const ToolTypeTraits& toolTypeTraits(ToolType type) noexcept { return kTraits[static_cast<std::size_t>(type)]; }

}  // namespace lithoscan::synth
