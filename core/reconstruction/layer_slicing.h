// The point-cloud slicing of seed paper section IV (steps 1-6) that separates the two sides of
// a sharp-edged artifact into layers, so that the sphere of influence of a point near a blade's
// margin (Fig. 4) no longer reaches the other side:
//   1. slicing direction: the artifact's longest principal axis; the second coordinate is the
//      middle axis and the sides are told apart along the shortest (thickness) axis;
//   2. slices of thickness twice the mean spacing;
//   3. each slice ordered by the second coordinate;
//   4. cut into subsets of equal size, each with its mass centre;
//   5. the polyline A0 A1 ... Ar+2 from the first point through the mass centres to the last;
//   6. each point's side of that polyline is its layer.
// It also measures the angle at both ends of every slice (where the polyline meets the margin),
// which decides automatically whether an artifact needs layers: blades and points have sharp
// margins, a pot sherd's rim is round.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace lithoscan::recon {

struct LayerSlicingOptions {
    float sliceThicknessFactor = 2.f;   // times the mean spacing (the paper's choice)
    std::size_t minSubsetPoints = 8;    // smallest subset of step 4
    std::size_t subsetsPerSlice = 16;   // subsets of a long slice (more follow a curved section)
    float marginProbeFactor = 8.f;      // margin angle measured within this many spacings of an end
    float sharpAngleDegrees = 50.f;     // a slice end sharper than this is a sharp margin
    float sharpFraction = 0.1f;         // this share of sharp slice ends makes the artifact sharp
};

struct LayerSplit {
    std::vector<std::uint8_t> layer;      // 0: the side towards +thickness axis, 1: the other
    Eigen::Vector3f sliceAxis, secondAxis, thicknessAxis;
    std::size_t slices = 0;
    std::size_t measuredEnds = 0, sharpEnds = 0;
    float medianEndAngleDegrees = 180.f;  // of the measured slice ends
    float sharpEndsFraction() const noexcept {
        return measuredEnds ? static_cast<float>(sharpEnds) / static_cast<float>(measuredEnds) : 0.f;
    }
};

LayerSplit splitIntoLayers(std::span<const Eigen::Vector3f> points, float meanSpacing,
                           const LayerSlicingOptions& options = {});

// The decision of `--layers auto`.
bool needsLayers(const LayerSplit& split, const LayerSlicingOptions& options = {});

}  // namespace lithoscan::recon
