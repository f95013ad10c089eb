#include "repair/hole_crease.h"

#include "repair/couple_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace lithoscan::repair {

CreaseSplit findCrease(std::span<const Eigen::Vector3f> loop, std::span<const Eigen::Vector3f> normals, float l,
                       const CreaseOptions& o) {
    CreaseSplit out;
    const std::size_t m = loop.size();
    if (m < 8 || m > o.maxLoopSize || !(l > 0)) return out;
    // The split of the loop into two arcs [a, b) and [b, a) (cyclic) whose normals agree best
    // within each: the largest |sum A| + |sum B|, from prefix sums.
    std::vector<Eigen::Vector3d> prefix(2 * m + 1, Eigen::Vector3d::Zero());
    for (std::size_t i = 0; i < 2 * m; ++i) prefix[i + 1] = prefix[i] + normals[i % m].cast<double>();
    auto sum = [&](std::size_t from, std::size_t count) { return Eigen::Vector3d(prefix[from + count] - prefix[from]); };
    const Eigen::Vector3d all = sum(0, m);
    // No two arcs' means can be further apart than twice the largest turn of a normal from the
    // mean of all (they lie in the cone of the normals): most holes stop here, in one pass.
    if (all.norm() > 0) {
        const Eigen::Vector3f mean = all.normalized().cast<float>();
        float least = 1.f;
        for (std::size_t i = 0; i < m; ++i) least = std::min(least, normals[i].dot(mean));
        if (least >= std::cos(0.5f * o.minDegrees * 3.14159265f / 180.f)) return out;
    }
    double best = -1;
    std::size_t a0 = 0, lenA = 0;
    const std::size_t minArc = 3;
    for (std::size_t a = 0; a < m; ++a)
        for (std::size_t len = minArc; len + minArc <= m; ++len) {
            const Eigen::Vector3d sa = sum(a, len);
            const double score = sa.norm() + (all - sa).norm();
            if (score > best) best = score, a0 = a, lenA = len;
        }
    const Eigen::Vector3d sA = sum(a0, lenA), sB = all - sA;
    if (sA.norm() == 0 || sB.norm() == 0) return out;
    const Eigen::Vector3f nA = sA.normalized().cast<float>(), nB = sB.normalized().cast<float>();
    if (nA.dot(nB) > std::cos(o.minDegrees * 3.14159265f / 180.f)) return out;
    // Each arc must be one face: normals near the arc's mean (not a gradual turn).
    double cohA = 0, cohB = 0;
    for (std::size_t k = 0; k < m; ++k) {
        const std::size_t i = (a0 + k) % m;
        if (k < lenA) cohA += normals[i].dot(nA);
        else cohB += normals[i].dot(nB);
    }
    if (cohA / double(lenA) < o.coherence || cohB / double(m - lenA) < o.coherence) return out;
    // The ends: at each passage from one arc to the other, of the two vertices there the one
    // whose normal lies most evenly between the faces'.
    auto balanced = [&](std::size_t i, std::size_t j) {
        auto tilt = [&](std::size_t k) { return std::abs(normals[k].dot(nA) - normals[k].dot(nB)); };
        return tilt(i) <= tilt(j) ? i : j;
    };
    const std::size_t endA = (a0 + lenA - 1) % m, startB = (a0 + lenA) % m;  // A -> B
    const std::size_t endB = (a0 + m - 1) % m, startA = a0;                  // B -> A
    out.from = balanced(endA, startB);
    out.to = balanced(endB, startA);
    if (out.from == out.to) return out;
    // The faces' normals near an end: the mean over each arc's vertices within 4 l.
    auto tangentAt = [&](std::size_t e) {
        Eigen::Vector3f na = Eigen::Vector3f::Zero(), nb = Eigen::Vector3f::Zero();
        for (std::size_t k = 0; k < m; ++k) {
            const std::size_t i = (a0 + k) % m;
            if (i == e || (loop[i] - loop[e]).norm() > 4.f * l) continue;
            (k < lenA ? na : nb) += normals[i];
        }
        if (na.squaredNorm() == 0) na = nA;
        if (nb.squaredNorm() == 0) nb = nB;
        return Eigen::Vector3f(na.normalized().cross(nb.normalized()));
    };
    const Eigen::Vector3f p = loop[out.from], q = loop[out.to];
    const Eigen::Vector3f chord = q - p;
    const float length = chord.norm();
    if (length < 2.f * l) return out;
    Eigen::Vector3f tp = tangentAt(out.from), tq = tangentAt(out.to);
    // Faces nearly parallel at an end (no line where they meet): a straight crease there.
    if (tp.norm() < 0.2f) tp = chord;
    if (tq.norm() < 0.2f) tq = chord;
    tp = tp.normalized() * length;
    tq = tq.normalized() * length;
    if (tp.dot(chord) < 0) tp = -tp;
    if (tq.dot(chord) < 0) tq = -tq;
    auto curve = [&](float s) { return cubicHermite(p, tp, q, tq, s); };
    // Arc length from a fine polyline, then points at about l apart (k = ceil(L / l), as the
    // candidates of equation (5)).
    constexpr int kFine = 64;
    std::vector<float> at(kFine + 1, 0.f);
    for (int i = 1; i <= kFine; ++i) at[i] = at[i - 1] + (curve(float(i) / kFine) - curve(float(i - 1) / kFine)).norm();
    const int k = static_cast<int>(std::ceil(at[kFine] / l));
    for (int j = 1; j < k; ++j) {
        const float want = at[kFine] * float(j) / float(k);
        const int i = static_cast<int>(std::upper_bound(at.begin(), at.end(), want) - at.begin()) - 1;
        const float f = (want - at[i]) / std::max(1e-12f, at[i + 1] - at[i]);
        out.points.push_back(curve((float(i) + f) / kFine));
    }
    // A crease that crosses the hole leaves both arcs well apart in its middle; one that would
    // run along an arc is a border that follows the edge (a hole reaching a margin, not
    // crossing it), which needs no crease.
    if (out.points.empty()) return out;
    const Eigen::Vector3f middle = out.points[out.points.size() / 2];
    float nearest = std::numeric_limits<float>::max();
    for (const Eigen::Vector3f& x : loop) nearest = std::min(nearest, (x - middle).norm());
    if (nearest < 0.25f * length) {
        out.points.clear();
        return out;
    }
    out.found = true;
    return out;
}

}  // namespace lithoscan::repair
