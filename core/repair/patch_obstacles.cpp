#include "repair/patch_obstacles.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "repair/self_intersection.h"

namespace lithoscan::repair {
namespace {

bool hasVertex(const Triangle& t, std::uint32_t v) { return t[0] == v || t[1] == v || t[2] == v; }

Triangle sorted3(Triangle t) {
    std::sort(t.begin(), t.end());
    return t;
}

// Whether t lies over u in the surface's sense: t, turned the way `up` says (the surface's
// side at its corners), faces within 60 degrees of u, t's corners are within half its
// longest edge of u's plane, and t projected into that plane overlaps u (the pair test's
// coplanar branch). A triangle between two new points on either side of a thin spike can
// pass just above or below the spike's face on a curved or noisy surface (Fig. 12's scraper:
// 0.02-0.04 mm off, edges of 0.15 mm), cutting nothing in space but leaving a gap round the
// tip that no patch can close without cutting the spike. The other side of a thin blade lies
// as close under a patch at its margin, facing the other way: not lain over; nor is a face
// across a sharp crease (normals far apart). For those only the test in space counts.
bool overlapsAlong(const Triangle& t, const std::array<Eigen::Vector3d, 3>& pt, const Eigen::Vector3d& up,
                   const Triangle& u, const std::array<Eigen::Vector3d, 3>& pu) {
    const Eigen::Vector3d nu = (pu[1] - pu[0]).cross(pu[2] - pu[0]);
    Eigen::Vector3d nt = (pt[1] - pt[0]).cross(pt[2] - pt[0]);
    if (nt.dot(up) < 0) nt = -nt;
    const double au = nu.norm(), at = nt.norm();
    if (!(au > 0) || !(at > 0) || up.squaredNorm() == 0 || nu.dot(nt) < 0.5 * au * at) return false;
    const Eigen::Vector3d n = nu / au;
    const double reach = 0.5 * std::max({(pt[0] - pt[1]).norm(), (pt[1] - pt[2]).norm(), (pt[2] - pt[0]).norm()});
    std::array<Eigen::Vector3d, 3> flat;
    for (int k = 0; k < 3; ++k) {
        const double h = (pt[k] - pu[0]).dot(n);
        if (std::abs(h) > reach) return false;
        flat[k] = pt[k] - h * n;
    }
    return facesIntersect(t, flat, u, pu);
}

}  // namespace

bool PatchObstacles::Frame::apart(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) const {
    if (u.squaredNorm() == 0.f) return false;
    const Eigen::Vector2f s[3] = {flat(a), flat(b), flat(c)};
    float size = 0.f;
    for (int k = 0; k < 3; ++k) size = std::max({size, (s[k] - s[(k + 1) % 3]).cwiseAbs().maxCoeff(),
                                                 (corner[k] - corner[(k + 1) % 3]).cwiseAbs().maxCoeff()});
    const float margin = 1e-3f * size;
    auto separates = [&](const Eigen::Vector2f* p, const Eigen::Vector2f* q) {
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector2f e = p[(k + 1) % 3] - p[k], n(-e.y(), e.x());
            float pMin = 1e30f, pMax = -1e30f, qMin = 1e30f, qMax = -1e30f;
            for (int j = 0; j < 3; ++j) {
                const float x = n.dot(p[j] - p[k]), y = n.dot(q[j] - p[k]);
                pMin = std::min(pMin, x), pMax = std::max(pMax, x), qMin = std::min(qMin, y), qMax = std::max(qMax, y);
            }
            const float scale = margin * e.norm();
            if (qMin > pMax + scale || qMax < pMin - scale) return true;
        }
        return false;
    };
    return separates(corner, s) || separates(s, corner);
}

std::uint64_t PatchObstacles::key(int x, int y, int z) const {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x) & 0x1fffffu) << 42) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(y) & 0x1fffffu) << 21) |
           static_cast<std::uint64_t>(static_cast<std::uint32_t>(z) & 0x1fffffu);
}

PatchObstacles::PatchObstacles(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> up,
                               std::span<const Triangle> faces, float cell)
    : points_(points), up_(up), faces_(faces), inv_(cell > 0.f ? 1.f / cell : 1.f) {
    lo_ = Eigen::Vector3f::Constant(1e30f), hi_ = Eigen::Vector3f::Constant(-1e30f);
    std::vector<std::pair<std::uint64_t, std::uint32_t>> entries;
    entries.reserve(2 * faces.size());
    for (std::uint32_t f = 0; f < faces.size(); ++f) {
        const Triangle& t = faces[f];
        Eigen::Vector3f a = points[t[0]], b = a;
        for (int k = 1; k < 3; ++k) a = a.cwiseMin(points[t[k]]), b = b.cwiseMax(points[t[k]]);
        lo_ = lo_.cwiseMin(a), hi_ = hi_.cwiseMax(b);
        boxLo_.push_back(a), boxHi_.push_back(b);
        Frame fr;
        fr.origin = points[t[0]];
        const Eigen::Vector3f n = (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]);
        fr.u = (points[t[1]] - points[t[0]]).normalized();
        fr.v = n.normalized().cross(fr.u);
        if (!fr.u.allFinite() || !fr.v.allFinite()) fr.u = fr.v = Eigen::Vector3f::Zero();  // no plane: always tested
        for (int k = 0; k < 3; ++k) fr.corner[k] = fr.flat(points[t[k]]);
        frame_.push_back(fr);
        const Eigen::Vector3i c0 = (a * inv_).array().floor().cast<int>(), c1 = (b * inv_).array().floor().cast<int>();
        for (int x = c0.x(); x <= c1.x(); ++x)
            for (int y = c0.y(); y <= c1.y(); ++y)
                for (int z = c0.z(); z <= c1.z(); ++z) entries.emplace_back(key(x, y, z), f);
    }
    std::sort(entries.begin(), entries.end());
    face_.reserve(entries.size());
    std::vector<std::uint64_t> keys;
    for (std::size_t i = 0; i < entries.size(); ++i) {
        if (i == 0 || entries[i].first != entries[i - 1].first) {
            keys.push_back(entries[i].first);
            start_.push_back(static_cast<std::uint32_t>(face_.size()));
        }
        face_.push_back(entries[i].second);
    }
    start_.push_back(static_cast<std::uint32_t>(face_.size()));
    // The cells in an open-addressing table (at most half full): a look-up is a hash and a
    // probe or two, where most look-ups find nothing (the cells inside the hole).
    std::size_t cap = 16;
    while (cap < 2 * keys.size()) cap *= 2;
    slotKey_.assign(cap, kEmpty);
    slotCell_.assign(cap, 0);
    for (std::uint32_t c = 0; c < keys.size(); ++c) {
        std::size_t h = slot(keys[c]);
        while (slotKey_[h] != kEmpty) h = (h + 1) & (cap - 1);
        slotKey_[h] = keys[c];
        slotCell_[h] = c;
    }
}

std::size_t PatchObstacles::slot(std::uint64_t k) const {
    return static_cast<std::size_t>((k * 0x9e3779b97f4a7c15ull) >> 40) & (slotKey_.size() - 1);
}

bool PatchObstacles::cuts(const Triangle& t, bool sectorsChecked) const {
    if (face_.empty()) return false;
    // t's box grown by the reach of overlapsAlong (half t's longest edge): what lies farther
    // off is neither cut nor lain over.
    const float reach = 0.5f * std::sqrt(std::max({(points_[t[0]] - points_[t[1]]).squaredNorm(),
                                                    (points_[t[1]] - points_[t[2]]).squaredNorm(),
                                                    (points_[t[2]] - points_[t[0]]).squaredNorm()}));
    Eigen::Vector3f a = points_[t[0]], b = a;
    for (int k = 1; k < 3; ++k) a = a.cwiseMin(points_[t[k]]), b = b.cwiseMax(points_[t[k]]);
    a.array() -= reach, b.array() += reach;
    // Most of a patch lies away from its border: one box test and no cell looked up.
    if ((a.array() > hi_.array()).any() || (b.array() < lo_.array()).any()) return false;
    const Eigen::Vector3i c0 = (a * inv_).array().floor().cast<int>(), c1 = (b * inv_).array().floor().cast<int>();
    const std::array<Eigen::Vector3d, 3> pt{points_[t[0]].cast<double>(), points_[t[1]].cast<double>(),
                                            points_[t[2]].cast<double>()};
    const Eigen::Vector3d up = (up_[t[0]] + up_[t[1]] + up_[t[2]]).cast<double>();
    // A face in several cells is tested once per cell it shares with t: few cells, so no set.
    std::uint32_t lastTested = UINT32_MAX;
    for (int x = c0.x(); x <= c1.x(); ++x)
        for (int y = c0.y(); y <= c1.y(); ++y)
            for (int z = c0.z(); z <= c1.z(); ++z) {
                const std::uint64_t k = key(x, y, z);
                std::size_t h = slot(k);
                while (slotKey_[h] != kEmpty && slotKey_[h] != k) h = (h + 1) & (slotKey_.size() - 1);
                if (slotKey_[h] == kEmpty) continue;
                const std::size_t c = slotCell_[h];
                for (std::uint32_t i = start_[c]; i < start_[c + 1]; ++i) {
                    const std::uint32_t f = face_[i];
                    if (f == lastTested) continue;
                    lastTested = f;
                    // Boxes apart (most faces in the cells near t): nothing to test.
                    if ((a.array() > boxHi_[f].array()).any() || (b.array() < boxLo_[f].array()).any()) continue;
                    const Triangle& u = faces_[f];
                    // About a shared vertex the assembly's sector test has seen the overlap
                    // (first: the cheapest test, and a proposal at the border shares one with
                    // most faces near it).
                    if (sectorsChecked && (hasVertex(u, t[0]) || hasVertex(u, t[1]) || hasVertex(u, t[2]))) continue;
                    // The same three vertices: the face itself, which the assembly already
                    // refuses as a duplicate; not an obstacle to itself.
                    if (sorted3(u) == sorted3(t)) continue;
                    // Apart in u's plane (both tests below look at t there or in space,
                    // where an overlap projects to one): nothing to test.
                    if (frame_[f].apart(points_[t[0]], points_[t[1]], points_[t[2]])) continue;
                    const std::array<Eigen::Vector3d, 3> pu{points_[u[0]].cast<double>(), points_[u[1]].cast<double>(),
                                                            points_[u[2]].cast<double>()};
                    if (facesIntersect(t, pt, u, pu) || overlapsAlong(t, pt, up, u, pu)) return true;
                }
            }
    return false;
}

}  // namespace lithoscan::repair
