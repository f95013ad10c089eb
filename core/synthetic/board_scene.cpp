#include "synthetic/board_scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>
#include <string>

#include <tbb/parallel_for.h>

#include "base/error.h"
#include "synthetic/random.h"
#include "synthetic/stable_pose.h"

namespace lithoscan::synth {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Share of the usable board the tools' footprints, grown by half the gap, may cover when sizes
// are chosen: random placement with contact moves fills well beyond this, so a scene that
// passes the size budget places at the first try.
constexpr double kFillBudget = 0.35;
constexpr int kSizeRounds = 4;  // on failure, shrink the tools and place again this often

// Footprint area over length^2 of a tool lying flat, per kind (measured on a few hundred tools).
double areaFactor(ToolType t) {
    switch (t) {
        case ToolType::Arrowhead: return 0.33;
        case ToolType::Knife: return 0.2;
        case ToolType::Scraper: return 0.52;
        case ToolType::Chopper: return 0.62;
        case ToolType::Handaxe: return 0.45;
        case ToolType::PotFragment: return 0.58;
    }
    return 0.6;
}

// A tool generated, laid on its chosen resting facet, with its footprint at zero yaw.
struct Prepared {
    Footprint base;          // footprint of (down * v).xy
    Eigen::Matrix3d down;    // rotation onto the resting facet (zero yaw)
    double lift = 0;         // z translation that puts the facet on z = 0
    double radius = 0;       // of `base` about the origin
    double area = 0;
    double width = 0, thickness = 0;
};

Prepared prepare(const ToolOptions& options, std::uint64_t poseSeed) {
    const StoneTool tool = makeStoneTool(options);
    const std::vector<RestingPose> poses = restingPoses(tool.mesh);
    Rng rng(poseSeed);
    const double pick = rng.uniform();
    std::size_t chosen = 0;
    for (double acc = 0.0; chosen < poses.size(); ++chosen) {
        acc += poses[chosen].probability;
        if (pick < acc) break;
    }
    chosen = std::min(chosen, poses.size() - 1);
    Prepared p;
    p.down = restingRotation(poses[chosen], 0.0);
    p.lift = poses[chosen].offset;
    std::vector<Eigen::Vector2d> projected(tool.mesh.vertices.size());
    for (std::size_t i = 0; i < projected.size(); ++i) {
        projected[i] = (p.down * tool.mesh.vertices.position(i).cast<double>()).head<2>();
    }
    p.base = convexHull2d(std::move(projected));
    for (const auto& q : p.base) p.radius = std::max(p.radius, q.norm());
    p.area = footprintArea(p.base);
    p.width = tool.width;
    p.thickness = tool.thickness;
    return p;
}

struct Placed {
    int id;
    Footprint footprint;
    Eigen::Vector2d centre;  // the point the radius is about
    double radius;
};

class Placer {
public:
    Placer(const BoardOptions& o) : options_(o) {}

    bool insideBoard(const Footprint& f) const {
        for (const auto& p : f) {
            if (p.x() < options_.border || p.x() > options_.boardWidth - options_.border ||
                p.y() < options_.border || p.y() > options_.boardDepth - options_.border) {
                return false;
            }
        }
        return true;
    }

    // Clear of every placed footprint by minGap, except `partner`, which is not checked.
    bool clear(const Footprint& f, const Eigen::Vector2d& centre, double radius, int partner = -1) const {
        for (const Placed& q : placed_) {
            if (q.id == partner) continue;
            if ((q.centre - centre).norm() - q.radius - radius >= options_.minGap) continue;
            if (footprintDistance(f, q.footprint) < options_.minGap) return false;
        }
        return true;
    }

    // The offset that puts `moving` (footprint about its own origin) `gap` from `fixed`, moving
    // away from fixedCentre along `direction`. The distance grows monotonically along the ray
    // (it is convex and zero where the polygons overlap), so bisection finds it.
    static Eigen::Vector2d slide(const Footprint& fixed, const Eigen::Vector2d& fixedCentre, double fixedRadius,
                                 const Footprint& moving, double movingRadius, const Eigen::Vector2d& direction,
                                 double gap) {
        double lo = 0.0, hi = fixedRadius + movingRadius + gap + 1.0;
        for (int i = 0; i < 64; ++i) {
            const double mid = 0.5 * (lo + hi);
            const Footprint m = transformFootprint(moving, 0.0, fixedCentre + mid * direction);
            (footprintDistance(fixed, m) < gap ? lo : hi) = mid;
        }
        return fixedCentre + hi * direction;
    }

    // A random position for a footprint, anywhere on the board, or touching a placed one at
    // minGap plus a little (which packs a crowded board).
    std::optional<Eigen::Vector2d> candidate(const Footprint& f, double radius, Rng& rng, bool contact) const {
        Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
        for (const auto& p : f) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        const double xMin = options_.border - lo.x(), xMax = options_.boardWidth - options_.border - hi.x();
        const double yMin = options_.border - lo.y(), yMax = options_.boardDepth - options_.border - hi.y();
        if (xMin > xMax || yMin > yMax) return std::nullopt;  // larger than the board
        const double ux = rng.uniform(), uy = rng.uniform(), pick = rng.uniform(), phi = rng.uniform(0.0, kTwoPi);
        const double extra = rng.uniform(0.0, 0.5 * options_.minGap + 1.0);
        if (contact && !placed_.empty()) {
            const Placed& q = placed_[std::min(placed_.size() - 1, static_cast<std::size_t>(pick * placed_.size()))];
            return slide(q.footprint, q.centre, q.radius, f, radius, {std::cos(phi), std::sin(phi)},
                         options_.minGap + extra);
        }
        return Eigen::Vector2d(xMin + ux * (xMax - xMin), yMin + uy * (yMax - yMin));
    }

    void add(int id, Footprint f, const Eigen::Vector2d& centre, double radius) {
        placed_.push_back({id, std::move(f), centre, radius});
    }
    const std::vector<Placed>& placed() const { return placed_; }

private:
    const BoardOptions& options_;
    std::vector<Placed> placed_;
};

void validate(const BoardOptions& o) {
    if (o.artifacts < 1) throw InvalidArgument("board scene: at least one artifact is needed");
    if (!(o.minGap >= 0.0) || !(o.border >= 0.0)) throw InvalidArgument("board scene: gaps must not be negative");
    if (o.closePairs < 0 || 2 * o.closePairs > o.artifacts) {
        throw InvalidArgument("board scene: " + std::to_string(o.closePairs) + " close pairs need " +
                              std::to_string(2 * o.closePairs) + " artifacts, there are " + std::to_string(o.artifacts));
    }
    if (!(o.closeGap >= 0.0)) throw InvalidArgument("board scene: the close gap must not be negative");
    if (!(o.boardWidth > 2 * o.border) || !(o.boardDepth > 2 * o.border)) {
        throw InvalidArgument("board scene: the board is smaller than its borders");
    }
    if (o.minLength != 0.0 && !(o.minLength >= kMinToolLength && o.minLength <= kMaxToolLength)) {
        throw InvalidArgument("board scene: minimum length outside [15, 150] mm");
    }
    if (o.maxLength != 0.0 && !(o.maxLength >= kMinToolLength && o.maxLength <= kMaxToolLength)) {
        throw InvalidArgument("board scene: maximum length outside [15, 150] mm");
    }
    if (o.minLength > 0.0 && o.maxLength > 0.0 && o.minLength > o.maxLength) {
        throw InvalidArgument("board scene: minimum length above maximum length");
    }
}

}  // namespace

BoardScene makeBoardScene(const BoardOptions& options, const Progress& progress) {
    validate(options);
    const std::size_t n = static_cast<std::size_t>(options.artifacts);
    const std::vector<ToolType> types =
        options.types.empty() ? std::vector<ToolType>(allToolTypes().begin(), allToolTypes().end()) : options.types;

    // Kinds and natural lengths, then one shrink factor that fits them into the budget.
    Rng sizes(deriveSeed(options.seed, 0x512e));
    std::vector<ToolType> kind(n);
    std::vector<double> natural(n);
    for (std::size_t i = 0; i < n; ++i) {
        kind[i] = types[sizes.below(types.size())];
        const ToolTypeTraits& t = toolTypeTraits(kind[i]);
        const double lo = options.minLength > 0 ? options.minLength : t.minLength;
        const double hi = std::max(lo, options.maxLength > 0 ? options.maxLength : t.maxLength);
        natural[i] = lo + sizes.uniform() * (hi - lo);
    }
    const double usable = (options.boardWidth - 2 * options.border) * (options.boardDepth - 2 * options.border);
    auto lengthAt = [&](std::size_t i, double shrink) { return std::max(kMinToolLength, shrink * natural[i]); };
    auto need = [&](double shrink) {
        double sum = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            const double side = std::sqrt(areaFactor(kind[i])) * lengthAt(i, shrink) + options.minGap;
            sum += side * side;
        }
        return sum;
    };
    if (need(0.0) > 2.0 * kFillBudget * usable) {
        throw Error("board scene: " + std::to_string(n) + " artifacts with a " + std::to_string(options.minGap) +
                    " mm gap do not fit on the " + std::to_string(options.boardWidth) + " x " +
                    std::to_string(options.boardDepth) + " mm board even at the smallest size (" +
                    std::to_string(kMinToolLength) + " mm)");
    }
    double shrink = 1.0;
    if (need(1.0) > kFillBudget * usable) {
        double lo = 0.0, hi = 1.0;
        for (int i = 0; i < 50; ++i) {
            const double mid = 0.5 * (lo + hi);
            (need(mid) > kFillBudget * usable ? hi : lo) = mid;
        }
        shrink = lo;
    }

    // Which artifacts form the close pairs.
    Rng pairing(deriveSeed(options.seed, 0x9a125));
    std::vector<int> shuffled(n);
    std::iota(shuffled.begin(), shuffled.end(), 0);
    for (std::size_t i = n; i > 1; --i) std::swap(shuffled[i - 1], shuffled[pairing.below(i)]);
    std::vector<std::pair<int, int>> pairs;
    for (int k = 0; k < options.closePairs; ++k) {
        const int a = shuffled[static_cast<std::size_t>(2 * k)], b = shuffled[static_cast<std::size_t>(2 * k + 1)];
        pairs.emplace_back(std::min(a, b), std::max(a, b));
    }

    for (int round = 0; round < kSizeRounds; ++round, shrink *= 0.85) {
        BoardScene scene;
        scene.boardWidth = options.boardWidth;
        scene.boardDepth = options.boardDepth;
        scene.seed = options.seed;
        scene.minGap = options.minGap;
        scene.border = options.border;
        scene.closeGap = options.closeGap;
        scene.artifacts.resize(n);
        std::vector<Prepared> prepared(n);
        // Generate and lay down the tools, in blocks so that progress and cancel are seen.
        constexpr std::size_t kBlock = 16;
        for (std::size_t begin = 0; begin < n; begin += kBlock) {
            progress.throwIfCancelled();
            const std::size_t end = std::min(n, begin + kBlock);
            tbb::parallel_for(begin, end, [&](std::size_t i) {
                SceneArtifact& a = scene.artifacts[i];
                a.id = static_cast<int>(i);
                a.tool.type = kind[i];
                a.tool.seed = deriveSeed(options.seed, 1000 + i);
                a.tool.length = lengthAt(i, shrink);
                a.tool.targetEdge = options.targetEdge;
                a.tool.maxFaces = options.maxFaces;
                prepared[i] = prepare(a.tool, deriveSeed(options.seed, 500000 + i));
                a.width = prepared[i].width;
                a.thickness = prepared[i].thickness;
            });
            progress.report(0.9 * static_cast<double>(end) / static_cast<double>(n), "generating artifacts");
        }

        // Place: the close pairs first (they need the most room), then the rest, largest first.
        Placer placer(options);
        Rng rng(deriveSeed(options.seed, 0x91ace00 + static_cast<std::uint64_t>(round)));
        auto finalise = [&](std::size_t i, double yaw, const Eigen::Vector2d& offset, Footprint footprint) {
            SceneArtifact& a = scene.artifacts[i];
            a.pose.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * prepared[i].down;
            a.pose.translation = {offset.x(), offset.y(), prepared[i].lift};
            a.footprint = footprint;
            placer.add(a.id, std::move(footprint), offset, prepared[i].radius);
        };
        bool failed = false;
        std::vector<char> inPair(n, 0);
        for (const auto& [a, b] : pairs) {
            inPair[static_cast<std::size_t>(a)] = inPair[static_cast<std::size_t>(b)] = 1;
            const Prepared& pa = prepared[static_cast<std::size_t>(a)];
            const Prepared& pb = prepared[static_cast<std::size_t>(b)];
            bool done = false;
            for (int attempt = 0; attempt < options.attemptsPerArtifact && !done; ++attempt) {
                const double yawA = rng.uniform(0.0, kTwoPi), yawB = rng.uniform(0.0, kTwoPi);
                const double phi = rng.uniform(0.0, kTwoPi);
                const Footprint fa0 = transformFootprint(pa.base, yawA, Eigen::Vector2d::Zero());
                const auto at = placer.candidate(fa0, pa.radius, rng, attempt % 2 == 1);
                if (!at) continue;
                const Footprint fa = transformFootprint(fa0, 0.0, *at);
                if (!placer.insideBoard(fa) || !placer.clear(fa, *at, pa.radius)) continue;
                const Footprint fb0 = transformFootprint(pb.base, yawB, Eigen::Vector2d::Zero());
                const Eigen::Vector2d bt = Placer::slide(fa, *at, pa.radius, fb0, pb.radius,
                                                         {std::cos(phi), std::sin(phi)}, options.closeGap);
                const Footprint fb = transformFootprint(fb0, 0.0, bt);
                if (!placer.insideBoard(fb) || !placer.clear(fb, bt, pb.radius)) continue;
                finalise(static_cast<std::size_t>(a), yawA, *at, fa);
                finalise(static_cast<std::size_t>(b), yawB, bt, fb);
                scene.closePairs.push_back({a, b, footprintDistance(fa, fb)});
                done = true;
            }
            if (!done) failed = true;
            if (failed) break;
        }
        std::vector<std::size_t> order;
        for (std::size_t i = 0; i < n; ++i) {
            if (!inPair[i]) order.push_back(i);
        }
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t x, std::size_t y) { return prepared[x].area > prepared[y].area; });
        std::size_t placedCount = 2 * scene.closePairs.size();
        for (std::size_t k = 0; k < order.size() && !failed; ++k) {
            const std::size_t i = order[k];
            bool done = false;
            for (int attempt = 0; attempt < options.attemptsPerArtifact && !done; ++attempt) {
                const double yaw = rng.uniform(0.0, kTwoPi);
                const Footprint f0 = transformFootprint(prepared[i].base, yaw, Eigen::Vector2d::Zero());
                // Mostly free positions at first; contact moves once the board fills up.
                const bool contact = attempt >= 40 && attempt % 2 == 0;
                const auto at = placer.candidate(f0, prepared[i].radius, rng, contact);
                if (!at) break;
                const Footprint f = transformFootprint(f0, 0.0, *at);
                if (!placer.insideBoard(f) || !placer.clear(f, *at, prepared[i].radius)) continue;
                finalise(i, yaw, *at, f);
                done = true;
            }
            if (!done) failed = true;
            else ++placedCount;
            if (k % 32 == 0) progress.report(0.9 + 0.1 * static_cast<double>(k) / static_cast<double>(order.size()), "placing");
        }
        if (!failed) {
            std::sort(scene.closePairs.begin(), scene.closePairs.end(),
                      [](const ClosePair& x, const ClosePair& y) { return x.a < y.a; });
            progress.report(1.0, "placed");
            return scene;
        }
        bool canShrink = false;
        for (std::size_t i = 0; i < n; ++i) canShrink |= lengthAt(i, shrink) > kMinToolLength;
        if (!canShrink || round + 1 == kSizeRounds) {
            throw Error("board scene: could place only " + std::to_string(placedCount) + " of " + std::to_string(n) +
                        " artifacts with a " + std::to_string(options.minGap) + " mm gap on the " +
                        std::to_string(options.boardWidth) + " x " + std::to_string(options.boardDepth) +
                        " mm board; ask for fewer artifacts or a smaller gap");
        }
    }
    throw Error("board scene: placement failed");  // not reached: the last round throws above
}

StoneTool posedArtifact(const BoardScene& scene, std::size_t index) {
    if (index >= scene.artifacts.size()) {
        throw InvalidArgument("board scene: no artifact " + std::to_string(index) + " (the scene has " +
                              std::to_string(scene.artifacts.size()) + ")");
    }
    const SceneArtifact& a = scene.artifacts[index];
    StoneTool tool = makeStoneTool(a.tool);
    PointCloud& v = tool.mesh.vertices;
    for (std::size_t i = 0; i < v.size(); ++i) v.setPosition(i, a.pose.apply(v.position(i).cast<double>()).cast<float>());
    const Eigen::Matrix3f r = a.pose.rotation.cast<float>();
    for (EdgeAngleSample& s : tool.margin) {
        s.position = v.position(s.vertex);
        s.tangent = r * s.tangent;
    }
    for (ScarInfo& s : tool.scars) {
        s.origin = a.pose.apply(s.origin.cast<double>()).cast<float>();
        s.direction = r * s.direction;
    }
    return tool;
}

BoardMesh makeBoardMesh(const BoardScene& scene, const Progress& progress) {
    const std::size_t n = scene.artifacts.size();
    std::vector<IndexedMesh> meshes(n);
    constexpr std::size_t kBlock = 16;
    for (std::size_t begin = 0; begin < n; begin += kBlock) {
        progress.throwIfCancelled();
        const std::size_t end = std::min(n, begin + kBlock);
        tbb::parallel_for(begin, end, [&](std::size_t i) { meshes[i] = std::move(posedArtifact(scene, i).mesh); });
        progress.report(0.9 * static_cast<double>(end) / static_cast<double>(n), "generating artifacts");
    }
    BoardMesh out;
    std::size_t vertices = 0, faces = 0;
    for (const IndexedMesh& m : meshes) {
        vertices += m.vertices.size();
        faces += m.triangles.size();
    }
    out.mesh.vertices.reserve(vertices);
    out.mesh.triangles.reserve(faces);
    out.mesh.faceLabels.reserve(faces);
    out.faceArtifact.reserve(faces);
    for (std::size_t i = 0; i < n; ++i) {
        const auto base = static_cast<std::uint32_t>(out.mesh.vertices.size());
        out.mesh.vertices.append(meshes[i].vertices);
        for (const Triangle& t : meshes[i].triangles) out.mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
        out.mesh.faceLabels.insert(out.mesh.faceLabels.end(), meshes[i].faceLabels.begin(), meshes[i].faceLabels.end());
        out.faceArtifact.insert(out.faceArtifact.end(), meshes[i].triangles.size(), static_cast<std::int32_t>(i));
        meshes[i] = IndexedMesh();
    }
    progress.report(1.0, "board mesh");
    return out;
}

}  // namespace lithoscan::synth
