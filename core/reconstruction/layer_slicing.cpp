#include "reconstruction/layer_slicing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

namespace lithoscan::recon {
namespace {

struct SlicePoint {
    float s, t;          // second coordinate and thickness coordinate
    std::uint32_t index;
};

// The angle at an end of a slice: between the mean directions from the end point to the
// nearby points of either layer, in the slice's (second, thickness) plane.
bool endAngle(const std::vector<SlicePoint>& pts, const std::vector<std::uint8_t>& layer, const SlicePoint& end,
              float radius, float& degrees) {
    Eigen::Vector2f dir[2] = {Eigen::Vector2f::Zero(), Eigen::Vector2f::Zero()};
    int count[2] = {0, 0};
    for (const SlicePoint& p : pts) {
        if (p.index == end.index) continue;
        const Eigen::Vector2f d(p.s - end.s, p.t - end.t);
        const float len = d.norm();
        if (len <= 0.f || len > radius) continue;
        const int l = layer[p.index];
        dir[l] += d / len;
        ++count[l];
    }
    if (count[0] < 3 || count[1] < 3) return false;
    const Eigen::Vector2f a = dir[0].normalized(), b = dir[1].normalized();
    degrees = std::acos(std::clamp(a.dot(b), -1.f, 1.f)) * 180.f / std::numbers::pi_v<float>;
    return true;
}

// The side test near one end of a slice, where the polyline's last segment (from the end point
// to the last mass centre) is a chord that need not stay inside the section: across a steep,
// concave margin (a scraper's retouched front) it cuts through the wall and gives the wall's
// lower part to the other side. Within `radius` of the end the sides are told apart by the
// bisector of the wedge there instead: the mean directions from the end point to either
// layer's nearby points, refined a few times from the labels it gives (two-means on the
// directions). Ends that are no wedge (a flat or rounded end, or one whose bisector does not
// point into the slice) keep the polyline's sides. `fromFront`: the end is the slice's first
// point (the slice is ordered by s).
void refineEnd(const std::vector<SlicePoint>& slice, bool fromFront, float radius, float spacing,
               std::vector<std::uint8_t>& layer) {
    const SlicePoint& end = fromFront ? slice.front() : slice.back();
    const std::size_t m = slice.size();
    const float minLength = 0.5f * spacing;  // nearer than this the direction is noise
    for (int iteration = 0; iteration < 3; ++iteration) {
        Eigen::Vector2f dir[2] = {Eigen::Vector2f::Zero(), Eigen::Vector2f::Zero()};
        int count[2] = {0, 0};
        for (std::size_t j = 0; j < m; ++j) {
            const SlicePoint& p = slice[fromFront ? j : m - 1 - j];
            if (std::abs(p.s - end.s) > radius) break;
            const Eigen::Vector2f d(p.s - end.s, p.t - end.t);
            const float len = d.norm();
            if (len < minLength || len > radius) continue;
            const int l = layer[p.index];
            dir[l] += d / len;
            ++count[l];
        }
        if (count[0] < 3 || count[1] < 3) return;
        const Eigen::Vector2f a = dir[0].normalized(), c = dir[1].normalized();
        if (a.dot(c) < -0.85f) return;  // flatter than about 150 degrees: no wedge
        const Eigen::Vector2f b = (a + c).normalized();
        if ((fromFront ? b.x() : -b.x()) < 0.5f) return;  // does not point into the slice
        // Layer 0 is the side of larger t: the perpendicular of b that points that way.
        const Eigen::Vector2f up = b.x() > 0 ? Eigen::Vector2f(-b.y(), b.x()) : Eigen::Vector2f(b.y(), -b.x());
        bool changed = false;
        for (std::size_t j = 0; j < m; ++j) {
            const SlicePoint& p = slice[fromFront ? j : m - 1 - j];
            if (std::abs(p.s - end.s) > radius) break;
            const Eigen::Vector2f d(p.s - end.s, p.t - end.t);
            if (d.norm() > radius) continue;
            const std::uint8_t l = d.dot(up) >= 0.f ? 0 : 1;
            if (layer[p.index] != l) {
                layer[p.index] = l;
                changed = true;
            }
        }
        if (!changed) return;
    }
}

// Steps 3-6 in one slice: writes the side and the slice's length of each of its points, and
// the margin angles at its ends (-1 where not measured).
void splitSlice(std::vector<SlicePoint>& slice, float spacing, const LayerSlicingOptions& o, bool measureEnds,
                std::vector<std::uint8_t>& layer, std::vector<float>& span, std::array<float, 2>& ends) {
    const std::size_t m = slice.size();
    // Step 3: order by the second coordinate.
    std::sort(slice.begin(), slice.end(), [](const SlicePoint& a, const SlicePoint& b) {
        return a.s != b.s ? a.s < b.s : a.index < b.index;
    });
    // Steps 4-5: subsets, mass centres, polyline from the first to the last point.
    const std::size_t k = std::max(o.minSubsetPoints, (m + o.subsetsPerSlice - 1) / o.subsetsPerSlice);
    std::vector<Eigen::Vector2f> line;
    line.emplace_back(slice.front().s, slice.front().t);
    for (std::size_t b = 0; b < m; b += k) {
        const std::size_t e = std::min(m, b + k);
        Eigen::Vector2f c = Eigen::Vector2f::Zero();
        for (std::size_t j = b; j < e; ++j) c += Eigen::Vector2f(slice[j].s, slice[j].t);
        line.push_back(c / static_cast<float>(e - b));
    }
    line.emplace_back(slice.back().s, slice.back().t);
    // Step 6: the side of the polyline (it is monotone in s, so interpolate t at s).
    std::size_t seg = 0;
    for (const SlicePoint& p : slice) {
        while (seg + 2 < line.size() && line[seg + 1].x() < p.s) ++seg;
        const Eigen::Vector2f& a = line[seg];
        const Eigen::Vector2f& b = line[seg + 1];
        const float w = b.x() > a.x() ? std::clamp((p.s - a.x()) / (b.x() - a.x()), 0.f, 1.f) : 0.5f;
        const float mid = a.y() + w * (b.y() - a.y());
        layer[p.index] = p.t >= mid ? 0 : 1;
        span[p.index] = slice.back().s - slice.front().s;
    }
    if (m >= 12 && slice.back().s - slice.front().s > 4.f * o.marginProbeFactor * spacing) {
        refineEnd(slice, true, o.marginProbeFactor * spacing, spacing, layer);
        refineEnd(slice, false, o.marginProbeFactor * spacing, spacing, layer);
    }
    // Margin angle at both ends.
    float deg = 0.f;
    // Only slices much wider than the probe: across a narrow slice (the rounded end of an
    // artifact) the probe would take the whole section for a sharp corner. A coarse scan of a
    // narrow blade (a 12 mm knife at 0.45 mm) has no slice four probes wide: there the probe
    // shrinks with the slice, down to a few spacings, so that its margins are still measured.
    const float width = slice.back().s - slice.front().s;
    const float radius = std::min(o.marginProbeFactor * spacing, width / 4.f);
    if (measureEnds && m >= 12 && radius >= 3.f * spacing) {
        if (endAngle(slice, layer, slice.front(), radius, deg)) ends[0] = deg;
        if (endAngle(slice, layer, slice.back(), radius, deg)) ends[1] = deg;
    }
}

// Steps 2-6 with the given axes: slices across sliceAxis, ordered along secondAxis, sides told
// along thicknessAxis. Writes each point's layer and the length of its slice; collects the
// margin angles at the slices' ends when asked. Returns the number of slices.
std::size_t sliceAndSplit(std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& origin,
                          const Eigen::Vector3f& sliceAxis, const Eigen::Vector3f& secondAxis,
                          const Eigen::Vector3f& thicknessAxis, float spacing, const LayerSlicingOptions& o,
                          std::vector<std::uint8_t>& layer, std::vector<float>& span, std::vector<float>* angles) {
    const std::size_t n = points.size();
    const float thickness = o.sliceThicknessFactor * spacing;
    float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
    std::vector<float> along(n);
    for (std::size_t i = 0; i < n; ++i) {
        along[i] = (points[i] - origin).dot(sliceAxis);
        lo = std::min(lo, along[i]);
        hi = std::max(hi, along[i]);
    }
    const std::size_t count = static_cast<std::size_t>((hi - lo) / thickness) + 1;
    std::vector<std::vector<SlicePoint>> slices(count);
    for (std::size_t i = 0; i < n; ++i) {
        const auto k = std::min(count - 1, static_cast<std::size_t>((along[i] - lo) / thickness));
        const Eigen::Vector3f d = points[i] - origin;
        slices[k].push_back({d.dot(secondAxis), d.dot(thicknessAxis), static_cast<std::uint32_t>(i)});
    }

    // Slices are independent (each writes only its own points): in parallel, with the margin
    // angles kept per slice and gathered in slice order, so the result is the same on any
    // number of threads.
    std::vector<std::array<float, 2>> sliceAngles(count, {-1.f, -1.f});
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 8), [&](const auto& range) {
        for (std::size_t si = range.begin(); si != range.end(); ++si)
            if (!slices[si].empty()) splitSlice(slices[si], spacing, o, angles != nullptr, layer, span, sliceAngles[si]);
    });
    if (angles)
        for (const auto& a : sliceAngles)
            for (float d : a)
                if (d >= 0.f) angles->push_back(d);
    return count;
}

}  // namespace

LayerSplit splitIntoLayers(std::span<const Eigen::Vector3f> points, float spacing, const LayerSlicingOptions& o) {
    LayerSplit split;
    const std::size_t n = points.size();
    split.layer.assign(n, 0);
    split.sliceAxis = Eigen::Vector3f::UnitX();
    split.secondAxis = Eigen::Vector3f::UnitY();
    split.thicknessAxis = Eigen::Vector3f::UnitZ();
    if (n < 4 || spacing <= 0.f) return split;

    // Step 1: principal axes.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : points) mean += p.cast<double>();
    mean /= static_cast<double>(n);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : points) {
        const Eigen::Vector3d d = p.cast<double>() - mean;
        cov.noalias() += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
    split.thicknessAxis = solver.eigenvectors().col(0).cast<float>();
    split.secondAxis = solver.eigenvectors().col(1).cast<float>();
    split.sliceAxis = solver.eigenvectors().col(2).cast<float>();
    const Eigen::Vector3f origin = mean.cast<float>();

    // Steps 2-6 along the longest axis, and once more along the middle axis. Slices across the
    // ends of the long axis cut the artifact's end caps obliquely (a scraper's steep front, an
    // arrowhead's tip), where a polyline through mass centres is no midline; there the slices
    // of the other direction are long and clean. Each point keeps the side found in the
    // direction whose slice through it is the longer.
    std::vector<float> angles;
    std::vector<std::uint8_t> layerAcross(n, 0);
    std::vector<float> spanAlong(n, 0.f), spanAcross(n, 0.f);
    tbb::parallel_invoke(
        [&] {
            split.slices = sliceAndSplit(points, origin, split.sliceAxis, split.secondAxis, split.thicknessAxis,
                                         spacing, o, split.layer, spanAlong, &angles);
        },
        [&] {
            sliceAndSplit(points, origin, split.secondAxis, split.sliceAxis, split.thicknessAxis, spacing, o,
                          layerAcross, spanAcross, nullptr);
        });
    for (std::size_t i = 0; i < n; ++i)
        if (spanAcross[i] > spanAlong[i]) split.layer[i] = layerAcross[i];
    split.measuredEnds = angles.size();
    split.sharpEnds = static_cast<std::size_t>(
        std::count_if(angles.begin(), angles.end(), [&](float a) { return a < o.sharpAngleDegrees; }));
    if (!angles.empty()) {
        std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
        split.medianEndAngleDegrees = angles[angles.size() / 2];
    }
    return split;
}

bool needsLayers(const LayerSplit& split, const LayerSlicingOptions& o) {
    return split.measuredEnds > 0 && split.sharpEndsFraction() >= o.sharpFraction;
}

}  // namespace lithoscan::recon
