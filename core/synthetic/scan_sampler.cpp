#include "synthetic/scan_sampler.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "base/error.h"
#include "synthetic/random.h"

namespace lithoscan::synth {
namespace {

// Points in a hash grid of cubic cells; each cell's points form a linked list. Open addressing
// keeps the table flat: this is the inner loop of the sampler.
class PointGrid {
public:
    PointGrid(double cell, std::size_t expected) : cell_(cell) {
        std::size_t size = 1024;
        while (size < 2 * expected) size *= 2;
        keys_.assign(size, kEmpty);
        heads_.assign(size, kNone);
        mask_ = size - 1;
    }

    void insert(std::uint32_t id, const Eigen::Vector3d& p) {
        if (points_.size() <= id) {
            points_.resize(id + 1);
            next_.resize(id + 1, kNone);
        }
        points_[id] = p;
        // Grow before the table gets crowded: probes stay short.
        if (2 * (used_ + 1) > keys_.size()) rehash();
        const std::size_t slot = findOrAdd(cellKey(p));
        next_[id] = heads_[slot];
        heads_[slot] = id;
    }

    // Calls f(id) for every stored point within `radius` of p; stops when f returns false.
    template <class F>
    void forNear(const Eigen::Vector3d& p, double radius, F f) const {
        const int reach = static_cast<int>(std::ceil(radius / cell_));
        const std::int64_t cx = coord(p.x()), cy = coord(p.y()), cz = coord(p.z());
        const double r2 = radius * radius;
        for (int dx = -reach; dx <= reach; ++dx) {
            for (int dy = -reach; dy <= reach; ++dy) {
                for (int dz = -reach; dz <= reach; ++dz) {
                    const std::size_t slot = find(pack(cx + dx, cy + dy, cz + dz));
                    if (slot == kNoSlot) continue;
                    for (std::uint32_t id = heads_[slot]; id != kNone; id = next_[id]) {
                        if ((points_[id] - p).squaredNorm() < r2 && !f(id)) return;
                    }
                }
            }
        }
    }

private:
    static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
    static constexpr std::uint32_t kNone = ~std::uint32_t(0);
    static constexpr std::size_t kNoSlot = ~std::size_t(0);

    std::int64_t coord(double v) const { return static_cast<std::int64_t>(std::floor(v / cell_)); }
    static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
        constexpr std::int64_t bias = 1 << 20;  // 21 bits a coordinate: +-1e6 cells
        return (static_cast<std::uint64_t>(x + bias) << 42) | (static_cast<std::uint64_t>(y + bias) << 21) |
               static_cast<std::uint64_t>(z + bias);
    }
    std::uint64_t cellKey(const Eigen::Vector3d& p) const { return pack(coord(p.x()), coord(p.y()), coord(p.z())); }
    static std::size_t hash(std::uint64_t k) {
        k ^= k >> 33;
        k *= 0xff51afd7ed558ccdULL;
        k ^= k >> 33;
        return static_cast<std::size_t>(k);
    }
    std::size_t find(std::uint64_t key) const {
        for (std::size_t slot = hash(key) & mask_;; slot = (slot + 1) & mask_) {
            if (keys_[slot] == key) return slot;
            if (keys_[slot] == kEmpty) return kNoSlot;
        }
    }
    std::size_t findOrAdd(std::uint64_t key) {
        for (std::size_t slot = hash(key) & mask_;; slot = (slot + 1) & mask_) {
            if (keys_[slot] == key) return slot;
            if (keys_[slot] == kEmpty) {
                keys_[slot] = key;
                ++used_;
                return slot;
            }
        }
    }
    void rehash() {
        std::vector<std::uint64_t> keys(keys_.size() * 2, kEmpty);
        std::vector<std::uint32_t> heads(keys.size(), kNone);
        keys.swap(keys_);
        heads.swap(heads_);
        mask_ = keys_.size() - 1;
        used_ = 0;
        for (std::size_t i = 0; i < keys.size(); ++i) {
            if (keys[i] == kEmpty) continue;
            const std::size_t slot = findOrAdd(keys[i]);
            heads_[slot] = heads[i];
        }
    }

    double cell_;
    std::vector<std::uint64_t> keys_;
    std::vector<std::uint32_t> heads_;
    std::vector<Eigen::Vector3d> points_;
    std::vector<std::uint32_t> next_;
    std::size_t mask_ = 0, used_ = 0;
};

struct Candidate {
    Eigen::Vector3d position;
    std::uint32_t face;
};

}  // namespace

SampledCloud sampleScan(const IndexedMesh& mesh, const SampleOptions& options) {
    if (!(options.spacing > 0.0)) throw InvalidArgument("scan sampler: spacing must be positive");
    if (!(options.noise >= 0.0)) throw InvalidArgument("scan sampler: noise must not be negative");
    if (!(options.dropout >= 0.0 && options.dropout < 1.0)) {
        throw InvalidArgument("scan sampler: dropout must be in [0, 1)");
    }
    if (!(options.dropoutRadius >= 0.0)) throw InvalidArgument("scan sampler: dropout radius must not be negative");
    if (!(options.oversampling >= 1.0)) throw InvalidArgument("scan sampler: oversampling must be at least 1");
    if (mesh.triangles.empty()) throw InvalidArgument("scan sampler: the mesh has no faces");

    const std::size_t faces = mesh.triangles.size();
    const PointCloud& v = mesh.vertices;
    for (const Triangle& t : mesh.triangles) {
        if (t[0] >= v.size() || t[1] >= v.size() || t[2] >= v.size()) {
            throw InvalidArgument("scan sampler: a face refers to a vertex that does not exist");
        }
    }
    auto corner = [&](std::size_t f, int k) -> Eigen::Vector3d { return v.position(mesh.triangles[f][k]).cast<double>(); };
    std::vector<double> area(faces);
    std::vector<Eigen::Vector3f> normal(faces);
    tbb::parallel_for(std::size_t(0), faces, [&](std::size_t f) {
        const Eigen::Vector3d n = (corner(f, 1) - corner(f, 0)).cross(corner(f, 2) - corner(f, 0));
        area[f] = 0.5 * n.norm();
        normal[f] = area[f] > 0.0 ? Eigen::Vector3f(n.normalized().cast<float>()) : Eigen::Vector3f::Zero();
    });
    const double totalArea = std::accumulate(area.begin(), area.end(), 0.0);
    if (!(totalArea > 0.0)) throw InvalidArgument("scan sampler: the mesh has no area");

    // Candidates: per face a count proportional to its area (the fraction decided by the face's
    // own random stream), so the set does not depend on how the work is split.
    const double radius = options.spacing / kSpacingOverRadius;
    const double density = options.oversampling / (options.spacing * options.spacing);
    std::vector<std::uint32_t> count(faces);
    tbb::parallel_for(std::size_t(0), faces, [&](std::size_t f) {
        Rng rng(deriveSeed(options.seed, f));
        const double expected = area[f] * density;
        count[f] = static_cast<std::uint32_t>(std::floor(expected + rng.uniform()));
    });
    std::vector<std::size_t> first(faces + 1, 0);
    for (std::size_t f = 0; f < faces; ++f) first[f + 1] = first[f] + count[f];
    const std::size_t total = first[faces];
    if (total > std::size_t(2'000'000'000)) throw InvalidArgument("scan sampler: spacing too fine for this mesh");
    std::vector<Candidate> candidates(total);
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order(total);
    tbb::parallel_for(std::size_t(0), faces, [&](std::size_t f) {
        Rng rng(deriveSeed(options.seed, f));
        rng.uniform();  // the draw that decided the count
        const Eigen::Vector3d a = corner(f, 0), b = corner(f, 1), c = corner(f, 2);
        for (std::size_t i = first[f]; i < first[f + 1]; ++i) {
            // Uniform on the triangle (Turk, "Generating random points in triangles", 1990).
            const double s = std::sqrt(rng.uniform()), t = rng.uniform();
            candidates[i] = {(1.0 - s) * a + s * (1.0 - t) * b + s * t * c, static_cast<std::uint32_t>(f)};
            order[i] = {rng.next(), static_cast<std::uint32_t>(i)};
        }
    });
    tbb::parallel_sort(order.begin(), order.end());

    // Dart throwing in the random order.
    const auto expectedKept = static_cast<std::size_t>(total / options.oversampling) + 16;
    PointGrid grid(radius, expectedKept);
    std::vector<std::uint32_t> kept;
    kept.reserve(expectedKept);
    for (const auto& [key, index] : order) {
        const Eigen::Vector3d& p = candidates[index].position;
        bool free = true;
        grid.forNear(p, radius, [&](std::uint32_t) { return free = false; });
        if (!free) continue;
        grid.insert(static_cast<std::uint32_t>(kept.size()), p);
        kept.push_back(index);
    }

    // Dropout: one by one, or in patches around random surviving points until the fraction
    // is reached.
    std::vector<char> lost(kept.size(), 0);
    std::size_t lostCount = 0;
    const auto target = static_cast<std::size_t>(std::llround(options.dropout * static_cast<double>(kept.size())));
    Rng dropRng(deriveSeed(options.seed, ~std::uint64_t(0)));
    if (options.dropout > 0.0 && options.dropoutRadius <= 0.0) {
        for (std::size_t i = 0; i < kept.size(); ++i) {
            if (dropRng.chance(options.dropout)) {
                lost[i] = 1;
                ++lostCount;
            }
        }
    } else if (options.dropout > 0.0) {
        while (lostCount < target) {
            const std::size_t centre = dropRng.below(kept.size());
            if (lost[centre]) continue;
            grid.forNear(candidates[kept[centre]].position, options.dropoutRadius, [&](std::uint32_t id) {
                if (!lost[id]) {
                    lost[id] = 1;
                    ++lostCount;
                }
                return true;
            });
        }
    }

    SampledCloud out;
    out.droppedPoints = lostCount;
    const std::size_t n = kept.size() - lostCount;
    out.cloud.resize(n);
    out.cloud.enableNormals();
    out.sourceFace.resize(n);
    std::size_t j = 0;
    for (std::size_t i = 0; i < kept.size(); ++i) {
        if (lost[i]) continue;
        const Candidate& c = candidates[kept[i]];
        const Eigen::Vector3f nrm = normal[c.face];
        Eigen::Vector3d p = c.position;
        if (options.noise > 0.0) {
            Rng noiseRng(deriveSeed(options.seed ^ 0x6e6f697365ULL, kept[i]));  // "noise"
            p += options.noise * noiseRng.normal() * nrm.cast<double>();
        }
        out.cloud.setPosition(j, p.cast<float>());
        out.cloud.setNormal(j, nrm);
        out.sourceFace[j] = c.face;
        ++j;
    }
    return out;
}

}  // namespace lithoscan::synth
