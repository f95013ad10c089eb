#include "processing/merging.h"

#include <chrono>
#include <cstdint>
#include <vector>

#include <tbb/parallel_for.h>

#include "geometry/knn_index.h"

namespace lithoscan::proc {

namespace {

std::size_t slotOf(Head h) { return h == Head::Unknown ? kHeadCount : static_cast<std::size_t>(h); }

}  // namespace

PointCloud mergeHeads(const PointCloud& cloud, const MergeOptions& options, MergeReport* report,
                      const Progress& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!cloud.hasHeads()) throw InvalidArgument("merging needs the head of every point (the cloud has no head ids)");
    if (!(options.spacingFactor > 0)) throw InvalidArgument("merging: the spacing factor must be positive");

    std::array<std::vector<std::uint32_t>, kHeadCount + 1> byHead;
    for (std::size_t i = 0; i < cloud.size(); ++i) byHead[slotOf(cloud.head(i))].push_back(static_cast<std::uint32_t>(i));

    MergeReport r;
    for (std::size_t h = 0; h <= kHeadCount; ++h) r.before[h] = byHead[h].size();
    r.pointsBefore = cloud.size();

    std::size_t key = slotOf(options.keyHead);
    if (byHead[key].size() < options.minKeyPoints) {
        std::size_t best = key;
        for (std::size_t h = 0; h <= kHeadCount; ++h)
            if (byHead[h].size() > byHead[best].size()) best = h;
        key = best;
    }
    r.keyHead = key == kHeadCount ? Head::Unknown : headFromIndex(static_cast<int>(key));

    std::vector<std::uint32_t> kept = byHead[key];
    std::vector<Eigen::Vector3f> keyPoints;
    keyPoints.reserve(cloud.size());
    for (auto i : kept) keyPoints.push_back(cloud.position(i));
    r.after[key] = kept.size();

    if (keyPoints.size() >= 2) {
        const KnnIndex keyIndex{std::span<const Eigen::Vector3f>(keyPoints)};
        r.keySpacing = meanSpacing(keyIndex.allNeighbors(1));
    }
    r.threshold = options.spacingFactor * r.keySpacing;
    progress.throwIfCancelled();

    std::vector<std::uint8_t> add;
    for (std::size_t h = 0; h <= kHeadCount; ++h) {
        if (h == key || byHead[h].empty()) continue;
        const auto& pts = byHead[h];
        add.assign(pts.size(), 0);
        if (keyPoints.empty()) {
            std::fill(add.begin(), add.end(), std::uint8_t{1});
        } else {
            const KnnIndex index{std::span<const Eigen::Vector3f>(keyPoints)};
            const float threshold = static_cast<float>(r.threshold);
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pts.size(), 4096), [&](const auto& range) {
                for (std::size_t j = range.begin(); j != range.end(); ++j)
                    add[j] = index.anyWithin(cloud.position(pts[j]), threshold) ? 0 : 1;
            });
        }
        for (std::size_t j = 0; j < pts.size(); ++j)
            if (add[j]) {
                kept.push_back(pts[j]);
                keyPoints.push_back(cloud.position(pts[j]));
                ++r.after[h];
            }
        progress.throwIfCancelled();
        progress.report(static_cast<double>(h + 1) / (kHeadCount + 1), "merging");
    }
    r.pointsAfter = kept.size();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (report) *report = r;
    return cloud.select(kept);
}

}  // namespace lithoscan::proc
