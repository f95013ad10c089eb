#include "synthetic/tool_designs.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "base/error.h"
#include "synthetic/random.h"

namespace lithoscan::synth {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kDenseOutline = 4096;  // points of the dense outline, enough for any resolution

double deg(double radians) { return radians * 180.0 / kPi; }
double rad(double degrees) { return degrees * kPi / 180.0; }

// The edge angle where the faces of slopes sTop, sBot keep the fractions fTop, fBot of their
// thickness (a scar's bowl at the margin scales a face's slope by its S).
double edgeAngle(double sTop, double fTop, double sBot, double fBot) {
    return deg(std::atan(sTop * fTop) + std::atan(sBot * fBot));
}

// The smallest scar depth a (the same on any face that has scars) that keeps the edge angle at
// or above minAngle, for scars on the top only or on both faces.
double minimumDepth(double sTop, double sBot, bool bothFaces, double minAngle) {
    auto angle = [&](double a) { return edgeAngle(sTop, a, sBot, bothFaces ? a : 1.0); };
    if (angle(1.0) <= minAngle) return 1.0;
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (angle(mid) < minAngle ? lo : hi) = mid;
    }
    return hi;
}

// Control polygon -> smooth outline about its own centroid, with low-frequency irregularity.
Polygon2 smoothOutline(const Polygon2& control, Rng& rng, double irregularity) {
    const int perSpan = (kDenseOutline + static_cast<int>(control.size()) - 1) / static_cast<int>(control.size());
    Polygon2 curve = closedBSpline(control, perSpan);
    const Eigen::Vector2d c = areaCentroid(curve);
    for (auto& p : curve) p -= c;
    std::vector<Harmonic> harmonics;
    for (int order = 2; order <= 5; ++order) {
        harmonics.push_back({order, irregularity * rng.uniform(0.3, 1.0) / order, rng.uniform(0.0, 2.0 * kPi)});
    }
    perturbRadially(curve, harmonics);
    return curve;
}

// Mirror-symmetric control polygon (about the x axis) from its upper half, counter-clockwise:
// `upper` runs from the +x end to the -x end through y > 0. Points with y == 0 are the ends.
Polygon2 mirrored(const Polygon2& upper) {
    Polygon2 all = upper;
    for (auto it = upper.rbegin(); it != upper.rend(); ++it) {
        if (it->y() > 0.0) all.emplace_back(it->x(), -it->y());
    }
    return all;
}

// Where the dense outline is at arc length s: point, unit tangent and inward normal.
struct MarginFrame {
    Eigen::Vector2d point, tangent, inward;
};

class MarginWalker {
public:
    explicit MarginWalker(const Polygon2& outline) : outline_(outline), arc_(arcLengths(outline, &total_)) {}
    double total() const { return total_; }
    MarginFrame at(double s) const {
        s -= total_ * std::floor(s / total_);
        const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
        const std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - arc_.begin()) - 1));
        const std::size_t n = outline_.size();
        const Eigen::Vector2d a = outline_[i], b = outline_[(i + 1) % n];
        const double len = (b - a).norm();
        const double f = len > 0.0 ? (s - arc_[i]) / len : 0.0;
        const Eigen::Vector2d t = (outline_[(i + 1) % n] - outline_[(i + n - 1) % n]).normalized();
        return {a + f * (b - a), t, Eigen::Vector2d(-t.y(), t.x())};
    }

private:
    const Polygon2& outline_;
    double total_ = 0.0;
    std::vector<double> arc_;
};

// A series of removals along the margin: sites every `spacing` mm (jittered), kept where
// `where(site)` holds; each bowl reaches `reach` mm inward and `width` * spacing across.
struct ScarSeries {
    FaceSide side = FaceSide::Top;
    double spacing = 5.0;
    double reachLo = 3.0, reachHi = 6.0;
    double widthLo = 0.6, widthHi = 0.85;  // half-width as a fraction of spacing
    double depthLo = 0.7, depthHi = 0.9;
    double notch = 0.06;  // scallop depth as a fraction of the half-width
    std::function<bool(const Eigen::Vector2d&)> where = [](const Eigen::Vector2d&) { return true; };
};

void addScarSeries(HeightfieldDesign& design, std::vector<Scallop>& scallops, Rng& rng, const ScarSeries& series) {
    const MarginWalker walker(design.outline);
    const double start = rng.uniform(0.0, series.spacing);
    for (double s = start; s < walker.total() + start - 0.5 * series.spacing;
         s += series.spacing * rng.uniform(0.8, 1.2)) {
        const MarginFrame f = walker.at(s);
        // Draw every parameter before the filter, so the sequence of draws is the same
        // whichever sites are kept.
        const double reach = rng.uniform(series.reachLo, series.reachHi);
        const double halfWidth = series.spacing * rng.uniform(series.widthLo, series.widthHi);
        const double depth = rng.uniform(series.depthLo, series.depthHi);
        const double inset = rng.uniform(0.0, 0.25);
        const double notch = halfWidth * series.notch * rng.uniform(0.5, 1.0);
        const double skew = rng.uniform(-0.25, 0.25);  // removals are rarely square to the edge
        if (!series.where(f.point)) continue;
        ScarBowl b;
        b.side = series.side;
        b.site = f.point;
        b.axis = (f.inward + skew * f.tangent).normalized();
        b.centre = f.point + inset * reach * b.axis;
        b.reach = reach;
        b.halfWidth = halfWidth;
        b.depth = depth;
        design.scars.push_back(b);
        scallops.push_back({s - walker.total() * std::floor(s / walker.total()), halfWidth, notch});
    }
}

// Cuts the scallops, then scales the outline and everything placed on it so that the tool is
// exactly `length` long along x.
void finish(HeightfieldDesign& design, const std::vector<Scallop>& scallops, double length) {
    cutScallops(design.outline, scallops);
    double lo = 1e300, hi = -1e300;
    for (const auto& p : design.outline) {
        lo = std::min(lo, p.x());
        hi = std::max(hi, p.x());
    }
    const double f = length / (hi - lo);
    for (auto& p : design.outline) p *= f;
    for (ScarBowl& b : design.scars) {
        b.site *= f;
        b.centre *= f;
        b.reach *= f;
        b.halfWidth *= f;
    }
    design.front.from *= f;
    design.front.to *= f;
    if (!isStarShaped(design.outline, Eigen::Vector2d::Zero())) {
        throw Error("synthetic tool: the outline is not star-shaped (a design fault)");
    }
}

SideProfile sharpSide(double height, double slope) {
    SideProfile s;
    s.height = height;
    s.slope = s.frontSlope = slope;
    return s;
}

HeightfieldDesign arrowhead(Rng& rng, double L) {
    const double W = L * rng.uniform(0.42, 0.62);
    Polygon2 upper;
    if (rng.chance(0.5)) {  // triangular point, straight or slightly concave base
        const double base = L * rng.uniform(0.0, 0.06);
        upper = {{0.5 * L, 0.0}, {0.5 * L, 0.0}, {0.1 * L, 0.34 * W}, {-0.42 * L, 0.55 * W}, {-0.5 * L, 0.45 * W},
                 {-0.5 * L + base, 0.0}};
    } else {  // leaf-shaped (lanceolate) point
        upper = {{0.5 * L, 0.0},         {0.5 * L, 0.0},         {0.2 * L, 0.42 * W},
                 {-0.15 * L, 0.55 * W},  {-0.42 * L, 0.38 * W},  {-0.5 * L, 0.0}};
    }
    HeightfieldDesign d;
    d.outline = smoothOutline(mirrored(upper), rng, 0.04);
    const double thickness = W * rng.uniform(0.16, 0.24);
    const double alpha = rng.uniform(37.0, 43.0);  // edge angle where no scar thins the margin
    const double tilt = rng.uniform(-2.0, 2.0);
    const double sTop = std::tan(rad(0.5 * alpha + tilt)), sBot = std::tan(rad(0.5 * alpha - tilt));
    d.sides[0] = sharpSide(0.5 * thickness * rng.uniform(0.9, 1.1), sTop);
    d.sides[1] = sharpSide(0.5 * thickness * rng.uniform(0.9, 1.1), sBot);
    const double aLo = std::max(0.62, minimumDepth(sTop, sBot, true, 26.5));
    std::vector<Scallop> scallops;
    for (FaceSide side : {FaceSide::Top, FaceSide::Bottom}) {
        ScarSeries s;
        s.side = side;
        s.spacing = W * rng.uniform(0.2, 0.3);
        s.reachLo = 0.3 * W;
        s.reachHi = 0.5 * W;
        s.depthLo = aLo;
        s.depthHi = std::max(aLo, 0.9);
        s.notch = 0.08;
        addScarSeries(d, scallops, rng, s);
    }
    d.working = WorkingEdge::All;
    finish(d, scallops, L);
    return d;
}

HeightfieldDesign knife(Rng& rng, double L) {
    const double W = L * rng.uniform(0.17, 0.28);
    const double tipY = W * rng.uniform(-0.15, 0.15);
    Polygon2 control = {{0.5 * L, tipY},           {0.38 * L, 0.45 * W},  {0.1 * L, 0.5 * W},
                        {-0.25 * L, 0.5 * W * rng.uniform(0.9, 1.05)}, {-0.45 * L, 0.36 * W},
                        {-0.5 * L, 0.1 * W},       {-0.5 * L, -0.1 * W},  {-0.45 * L, -0.36 * W},
                        {-0.25 * L, -0.5 * W * rng.uniform(0.9, 1.05)}, {0.1 * L, -0.5 * W},
                        {0.38 * L, -0.45 * W}};
    if (rng.chance(0.5)) control.insert(control.begin(), control.front());  // a pointed distal end
    HeightfieldDesign d;
    d.outline = smoothOutline(control, rng, 0.015);
    // Blades curve: the ventral face is concave along the length (sagitta 1-3 % of L).
    d.mid.kxx = 8.0 * rng.uniform(0.01, 0.03) / L;
    const double beta = rng.uniform(6.0, 9.0);        // ventral share of the edge angle
    const double alphaTop = rng.uniform(27.0, 29.5);  // dorsal share
    const double sTop = std::tan(rad(alphaTop)), sBot = std::tan(rad(beta));
    d.sides[0] = sharpSide(W * rng.uniform(0.14, 0.2), sTop);
    d.sides[1] = sharpSide(W * rng.uniform(0.025, 0.05), sBot);
    const double aLo = std::max(0.62, minimumDepth(sTop, sBot, false, 26.5));
    // The two earlier blade removals whose scars meet in the dorsal ridge.
    const int blades = rng.chance(0.3) ? 3 : 2;
    for (int k = 0; k < blades; ++k) {
        ScarBowl b;
        b.side = FaceSide::Top;
        const double y = (k == 2 ? 0.0 : (k == 0 ? 1.0 : -1.0)) * W * rng.uniform(0.2, 0.32);
        b.centre = {L * rng.uniform(-0.1, 0.1), y};
        b.site = {-0.5 * L, y};  // struck from the platform at the proximal end
        b.axis = {1.0, 0.0};
        b.reach = L * rng.uniform(0.55, 0.75);
        b.halfWidth = W * rng.uniform(0.4, 0.6) * (k == 2 ? 0.6 : 1.0);
        b.depth = rng.uniform(std::max(aLo, 0.72), std::max(aLo, 0.85));
        d.scars.push_back(b);
    }
    // Marginal retouch along stretches of the lateral edges.
    std::vector<Scallop> scallops;
    for (int edge = 0; edge < 2; ++edge) {
        const bool retouched = rng.chance(0.8);
        const double a = L * rng.uniform(-0.45, 0.0), b = L * rng.uniform(0.05, 0.45);
        ScarSeries s;
        s.side = FaceSide::Top;
        s.spacing = W * rng.uniform(0.12, 0.2);
        s.reachLo = 0.12 * W;
        s.reachHi = 0.25 * W;
        s.depthLo = aLo;
        s.depthHi = std::max(aLo, 0.92);
        const double sign = edge == 0 ? 1.0 : -1.0;
        s.where = [=](const Eigen::Vector2d& p) { return retouched && p.y() * sign > 0 && p.x() > a && p.x() < b; };
        addScarSeries(d, scallops, rng, s);
    }
    d.working = WorkingEdge::All;
    finish(d, scallops, L);
    return d;
}

HeightfieldDesign scraper(Rng& rng, double L) {
    const double W = L * rng.uniform(0.55, 0.75);
    const Polygon2 upper = {{0.5 * L, 0.0},        {0.46 * L, 0.3 * W},  {0.3 * L, 0.5 * W}, {0.0, 0.52 * W},
                            {-0.3 * L, 0.42 * W},  {-0.46 * L, 0.2 * W}, {-0.5 * L, 0.0}};
    HeightfieldDesign d;
    d.outline = smoothOutline(mirrored(upper), rng, 0.03);
    d.mid.kxx = 8.0 * rng.uniform(0.0, 0.02) / L;
    const double beta = rng.uniform(5.0, 8.0);           // ventral share, everywhere
    const double front = rng.uniform(67.0, 76.0);        // dorsal share at the retouched front
    const double lateral = rng.uniform(30.0, 40.0);      // dorsal share along the sides
    const double sBot = std::tan(rad(beta));
    d.sides[0] = sharpSide(W * rng.uniform(0.16, 0.24), std::tan(rad(lateral)));
    d.sides[0].frontSlope = std::tan(rad(front));
    d.sides[1] = sharpSide(W * rng.uniform(0.03, 0.05), sBot);
    // A wide blend: a short one would leave a visible crease across the dorsal face.
    const double frontFrom = L * rng.uniform(-0.05, 0.03);
    d.front = {frontFrom, frontFrom + L * rng.uniform(0.18, 0.24)};
    const double aLo = std::max({0.6, minimumDepth(d.sides[0].frontSlope, sBot, false, 62.0),
                                 minimumDepth(d.sides[0].slope, sBot, false, 26.0)});
    std::vector<Scallop> scallops;
    {  // earlier, larger removals on the dorsal face, from the sides and the butt
        ScarSeries s;
        s.side = FaceSide::Top;
        s.spacing = W * rng.uniform(0.35, 0.5);
        s.reachLo = 0.3 * W;
        s.reachHi = 0.5 * W;
        s.widthLo = 0.5;
        s.widthHi = 0.7;
        s.depthLo = std::max(aLo, 0.72);
        s.depthHi = std::max(aLo, 0.88);
        const double limit = d.front.from;
        s.where = [=](const Eigen::Vector2d& p) { return p.x() < limit; };
        addScarSeries(d, scallops, rng, s);
    }
    {  // the abrupt retouch of the scraping front
        ScarSeries s;
        s.side = FaceSide::Top;
        s.spacing = W * rng.uniform(0.07, 0.11);
        s.reachLo = 0.15 * W;
        s.reachHi = 0.3 * W;
        s.widthLo = 0.5;
        s.widthHi = 0.7;
        s.depthLo = std::max(aLo, 0.78);
        s.depthHi = std::max(aLo, 0.95);
        s.notch = 0.1;
        const double limit = d.front.from;
        s.where = [=](const Eigen::Vector2d& p) { return p.x() >= limit; };
        addScarSeries(d, scallops, rng, s);
    }
    d.working = WorkingEdge::Front;
    finish(d, scallops, L);
    return d;
}

HeightfieldDesign chopper(Rng& rng, double L) {
    const double W = L * rng.uniform(0.65, 0.85);
    const double egg = rng.uniform(-0.15, 0.15);  // one end broader than the other
    Polygon2 control;
    for (int k = 0; k < 12; ++k) {
        const double phi = 2.0 * kPi * k / 12.0;
        const double x = 0.52 * L * std::cos(phi);
        control.emplace_back(x, 0.52 * W * std::sin(phi) * (1.0 + egg * x / L));
    }
    HeightfieldDesign d;
    d.outline = smoothOutline(control, rng, 0.05);
    const double thickness = W * rng.uniform(0.42, 0.6);
    const double split = rng.uniform(0.45, 0.55);
    const double alpha = rng.uniform(80.0, 86.0);  // at the worked end, no scar at the margin
    const double tilt = rng.uniform(-3.0, 3.0);
    const double sTop = std::tan(rad(0.5 * alpha + tilt)), sBot = std::tan(rad(0.5 * alpha - tilt));
    const double rim = 0.5 * W * rng.uniform(0.7, 0.95);  // a domed pebble
    for (int side = 0; side < 2; ++side) {
        SideProfile& s = d.sides[side];
        s = sharpSide(thickness * (side == 0 ? split : 1.0 - split), side == 0 ? sTop : sBot);
        s.rounded = 1.0;       // cortex: the pebble's rounded surface
        s.frontRounded = 0.0;  // the worked end is knapped sharp
        s.rimRadius = rim;
    }
    const double to = L * rng.uniform(0.12, 0.22);
    d.front = {to - L * rng.uniform(0.08, 0.12), to};
    const bool bifacial = rng.chance(0.4);
    const double aLo = std::max(0.7, minimumDepth(sTop, sBot, bifacial, 62.0));
    std::vector<Scallop> scallops;
    for (FaceSide side : {FaceSide::Top, FaceSide::Bottom}) {
        ScarSeries s;
        s.side = side;
        s.spacing = W * rng.uniform(0.22, 0.32);
        s.reachLo = 0.25 * W;
        s.reachHi = 0.45 * W;
        s.widthLo = 0.55;
        s.widthHi = 0.8;
        s.depthLo = aLo;
        s.depthHi = std::max(aLo, 0.88);
        s.notch = 0.05;
        const double limit = 0.8 * d.front.from;
        const bool active = side == FaceSide::Top || bifacial;
        s.where = [=](const Eigen::Vector2d& p) { return active && p.x() > limit; };
        addScarSeries(d, scallops, rng, s);
    }
    d.working = WorkingEdge::Front;
    finish(d, scallops, L);
    return d;
}

HeightfieldDesign handaxe(Rng& rng, double L) {
    const double W = L * rng.uniform(0.55, 0.68);
    const Polygon2 upper = {{0.5 * L, 0.0},        {0.5 * L, 0.0},       {0.25 * L, 0.34 * W},
                            {-0.05 * L, 0.5 * W},  {-0.3 * L, 0.53 * W}, {-0.47 * L, 0.32 * W},
                            {-0.5 * L, 0.0}};
    HeightfieldDesign d;
    d.outline = smoothOutline(mirrored(upper), rng, 0.04);
    const double thickness = W * rng.uniform(0.34, 0.48);
    const double alpha = rng.uniform(60.0, 66.0);
    const double tilt = rng.uniform(-2.0, 2.0);
    const double sTop = std::tan(rad(0.5 * alpha + tilt)), sBot = std::tan(rad(0.5 * alpha - tilt));
    d.sides[0] = sharpSide(0.5 * thickness * rng.uniform(0.92, 1.08), sTop);
    d.sides[1] = sharpSide(0.5 * thickness * rng.uniform(0.92, 1.08), sBot);
    const double aLo = std::max(0.68, minimumDepth(sTop, sBot, true, 47.0));
    std::vector<Scallop> scallops;
    for (FaceSide side : {FaceSide::Top, FaceSide::Bottom}) {
        ScarSeries s;
        s.side = side;
        s.spacing = W * rng.uniform(0.16, 0.26);
        s.reachLo = 0.3 * W;
        s.reachHi = 0.55 * W;
        s.depthLo = aLo;
        s.depthHi = std::max(aLo, 0.9);
        s.notch = 0.06;
        addScarSeries(d, scallops, rng, s);
    }
    d.working = WorkingEdge::All;
    finish(d, scallops, L);
    return d;
}

HeightfieldDesign potFragment(Rng& rng, double L) {
    const double W = L * rng.uniform(0.55, 0.9);
    const int corners = rng.between(5, 8);
    Polygon2 control;
    for (int k = 0; k < corners; ++k) {
        const double phi = 2.0 * kPi * (k + rng.uniform(-0.25, 0.25)) / corners;
        const double r = rng.uniform(0.75, 1.0);
        control.emplace_back(0.5 * L * r * std::cos(phi), 0.5 * W * r * std::sin(phi));
    }
    HeightfieldDesign d;
    d.outline = smoothOutline(control, rng, 0.03);
    // The vessel wall: curved around the pot (radius 60-180 mm) and gently along its profile.
    const double k1 = 1.0 / rng.uniform(60.0, 180.0);
    const double k2 = k1 * rng.uniform(-0.4, 0.6);
    const double psi = rng.uniform(0.0, kPi);
    const double c = std::cos(psi), s = std::sin(psi);
    d.mid.kxx = k1 * c * c + k2 * s * s;
    d.mid.kyy = k1 * s * s + k2 * c * c;
    d.mid.kxy = (k1 - k2) * c * s;
    const double wall = std::min(rng.uniform(6.0, 10.0), W / 3.0);
    for (SideProfile& side : d.sides) {
        side = sharpSide(0.5 * wall, 1.0);
        side.rounded = side.frontRounded = 1.0;
        side.rimRadius = 0.5 * wall;  // a semicircular break
    }
    d.working = WorkingEdge::None;
    finish(d, {}, L);
    return d;
}

}  // namespace

HeightfieldDesign designTool(ToolType type, std::uint64_t seed, double length) {
    Rng rng(deriveSeed(seed, 1));
    switch (type) {
        case ToolType::Arrowhead: return arrowhead(rng, length);
        case ToolType::Knife: return knife(rng, length);
        case ToolType::Scraper: return scraper(rng, length);
        case ToolType::Chopper: return chopper(rng, length);
        case ToolType::Handaxe: return handaxe(rng, length);
        case ToolType::PotFragment: return potFragment(rng, length);
    }
    throw InvalidArgument("synthetic tool: unknown tool type");
}

}  // namespace lithoscan::synth
