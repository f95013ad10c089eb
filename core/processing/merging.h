// Merging the four heads' points of one artifact by the seed paper's rule (section III, Fig. 3):
// one head's points are the key set (head A); a point of another head is added to the key set
// when the distance to its nearest key-set point exceeds the average distance between adjacent
// points. The paper: a stone chopper went from 240,478 points to 160,801.
//
// Order and determinism: the heads are added one after another (B, then C, then D, skipping
// the key head), and every point of a head is tested against the key set as it stood before
// that head was added. A head's own points are already at single-head spacing, so they are not
// tested against each other; the test of one head is a parallel loop whose result does not
// depend on the thread count or on the order of the points within the head.
#pragma once

#include <array>
#include <cstddef>

#include "base/progress.h"
#include "geometry/head.h"
#include "geometry/point_cloud.h"

namespace lithoscan::proc {

struct MergeOptions {
    Head keyHead = Head::A;          // the paper's key set
    double spacingFactor = 1.0;      // threshold = factor x the key set's average spacing (the paper: 1)
    // A key head with fewer points than this (an artifact head A hardly saw) hands the key role
    // to the head with the most points.
    std::size_t minKeyPoints = 32;
};

struct MergeReport {
    std::array<std::size_t, kHeadCount + 1> before{}, after{};  // per head A..D, then Unknown
    std::size_t pointsBefore = 0, pointsAfter = 0;
    Head keyHead = Head::A;
    double keySpacing = 0;  // mm: the key set's mean nearest-neighbour distance
    double threshold = 0;   // mm: the distance a point must exceed to be added
    double seconds = 0;
};

// The merged cloud: the key head's points first, then the added points of each head in head
// order; every channel of the input is kept. The cloud must carry head ids (InvalidArgument
// otherwise); points of an unknown head are treated as one more head after D.
PointCloud mergeHeads(const PointCloud& cloud, const MergeOptions& options = {}, MergeReport* report = nullptr,
                      const Progress& progress = {});

}  // namespace lithoscan::proc
