// Point insertion into a hole's patch (patch_insertion.h): splits and Lawson flips restricted to
// the patch, in the hole's plane or in space.
#include "repair/patch_insertion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "mesh/loop_triangulation.h"

using namespace lithoscan;
using namespace lithoscan::repair;

namespace {

struct Plane {
    std::vector<Eigen::Vector3f> pts;
    std::vector<Eigen::Vector2f> uv;
    std::uint32_t add(float x, float y, float z = 0) {
        pts.emplace_back(x, y, z);
        uv.emplace_back(x, y);
        return static_cast<std::uint32_t>(pts.size() - 1);
    }
};

// Each half-edge's face; every half-edge at most once.
std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> halfEdges(const std::vector<Triangle>& faces) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> out;
    for (std::size_t f = 0; f < faces.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            const auto key = std::pair{faces[f][k], faces[f][(k + 1) % 3]};
            EXPECT_EQ(out.count(key), 0u) << "half-edge " << key.first << "-" << key.second << " twice";
            out[key] = f;
        }
    return out;
}

std::size_t borderEdges(const std::vector<Triangle>& faces) {
    const auto he = halfEdges(faces);
    std::size_t n = 0;
    for (const auto& [e, f] : he) n += he.count({e.second, e.first}) ? 0 : 1;
    return n;
}

// Whether every inner edge is locally Delaunay in the plane: the opposite angles sum to at
// most pi.
std::size_t nonDelaunayEdges(const Plane& s, const std::vector<Triangle>& faces) {
    const auto he = halfEdges(faces);
    auto third = [&](std::size_t f, std::uint32_t a, std::uint32_t b) {
        for (std::uint32_t v : faces[f])
            if (v != a && v != b) return v;
        return a;
    };
    auto angle = [&](std::uint32_t apex, std::uint32_t a, std::uint32_t b) {
        const Eigen::Vector3f u = s.pts[a] - s.pts[apex], v = s.pts[b] - s.pts[apex];
        return std::atan2(u.cross(v).norm(), u.dot(v));
    };
    std::size_t bad = 0;
    for (const auto& [e, f] : he) {
        const auto twin = he.find({e.second, e.first});
        if (twin == he.end() || e.first > e.second) continue;
        const float sum = angle(third(f, e.first, e.second), e.first, e.second) +
                          angle(third(twin->second, e.first, e.second), e.first, e.second);
        if (sum > 3.14159265f + 1e-4f) ++bad;
    }
    return bad;
}

}  // namespace

TEST(PatchInsertion, PointsGoIntoASquareAndTheResultIsDelaunay) {
    // A square closed by its one diagonal, 49 points inside in a shuffled order: every point
    // in, every face counter-clockwise, the border untouched, every inner edge Delaunay (a flip
    // that lost the half-edge it handed over left edges that could not be flipped again).
    Plane s;
    for (auto [x, y] : {std::pair{0.f, 0.f}, {8.f, 0.f}, {8.f, 8.f}, {0.f, 8.f}}) s.add(x, y);
    std::vector<Triangle> faces{{0, 1, 2}, {0, 2, 3}};
    std::vector<std::uint32_t> insert;
    for (int i = 1; i < 8; ++i)
        for (int j = 1; j < 8; ++j) insert.push_back(s.add(static_cast<float>(i) + 0.013f * j, static_cast<float>(j) + 0.011f * i));
    std::shuffle(insert.begin(), insert.end(), std::mt19937(3));
    PatchInsertionOptions o;
    o.cell = 1.0;
    const PatchInsertionReport r = insertIntoPatch(s.pts, s.uv, faces, 0, insert, o);
    EXPECT_EQ(r.inserted, insert.size());
    EXPECT_EQ(r.skipped, 0u);
    EXPECT_EQ(faces.size(), 2 + 2 * insert.size());
    EXPECT_EQ(borderEdges(faces), 4u);
    for (const Triangle& t : faces) {
        const Eigen::Vector3f n = (s.pts[t[1]] - s.pts[t[0]]).cross(s.pts[t[2]] - s.pts[t[0]]);
        EXPECT_GT(n.z(), 0.f);
        EXPECT_TRUE(properFace(s.pts, t, o.minShape));
    }
    EXPECT_EQ(nonDelaunayEdges(s, faces), 0u);
}

TEST(PatchInsertion, OnlyThePatchChanges) {
    // Faces before regionStart (the mesh's about the hole) keep their place and their edges
    // are never flipped, even where the flip would make the pair Delaunay.
    Plane s;
    const auto a = s.add(0, 0), b = s.add(4, 0), c = s.add(2, 3), d = s.add(2, -0.3f);
    std::vector<Triangle> faces{{b, a, d}, {a, b, c}};  // a thin mesh face below the patch face
    const std::vector<Triangle> mesh{faces[0]};
    const std::uint32_t p = s.add(2, 1);
    const PatchInsertionReport r = insertIntoPatch(s.pts, s.uv, faces, 1, std::vector<std::uint32_t>{p});
    EXPECT_EQ(r.inserted, 1u);
    EXPECT_EQ(faces[0], mesh[0]);
    EXPECT_EQ(faces.size(), 4u);
    for (std::size_t f = 1; f < faces.size(); ++f) EXPECT_TRUE(faces[f][0] == p || faces[f][1] == p || faces[f][2] == p);
}

TEST(PatchInsertion, APointOnTheBorderLineIsLeftOut) {
    // A point nearer than minBorderGap to an edge of the patch's border would make a sliver
    // there: left out, in no face.
    Plane s;
    for (auto [x, y] : {std::pair{0.f, 0.f}, {4.f, 0.f}, {4.f, 4.f}, {0.f, 4.f}}) s.add(x, y);
    std::vector<Triangle> faces{{0, 1, 2}, {0, 2, 3}};
    const std::uint32_t near = s.add(2.f, 0.05f), inside = s.add(1.f, 2.5f);
    PatchInsertionOptions o;
    o.minBorderGap = 0.2;
    const PatchInsertionReport r = insertIntoPatch(s.pts, s.uv, faces, 0, std::vector<std::uint32_t>{near, inside}, o);
    EXPECT_EQ(r.inserted, 1u);
    EXPECT_EQ(r.skipped, 1u);
    for (const Triangle& t : faces) EXPECT_FALSE(t[0] == near || t[1] == near || t[2] == near);
    // Without the gap the same point goes in.
    std::vector<Triangle> again{{0, 1, 2}, {0, 2, 3}};
    EXPECT_EQ(insertIntoPatch(s.pts, s.uv, again, 0, std::vector<std::uint32_t>{near, inside}).inserted, 2u);
}

TEST(PatchInsertion, InSpaceOnASphereCapEveryFaceFacesOut) {
    // A cap of a unit sphere (30 degrees from the pole) closed by a fan, the points on the
    // sphere inside it, put in without the plane (inPlane = false): every face faces away
    // from the centre and lies near the sphere.
    std::vector<Eigen::Vector3f> pts;
    const int m = 24;
    const float cap = 0.5236f;
    for (int i = 0; i < m; ++i) {
        const float phi = 6.2831853f * static_cast<float>(i) / m;
        pts.emplace_back(std::sin(cap) * std::cos(phi), std::sin(cap) * std::sin(phi), std::cos(cap));
    }
    std::vector<Triangle> faces;
    for (int i = 1; i + 1 < m; ++i) faces.push_back({0, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i + 1)});
    std::vector<std::uint32_t> insert;
    for (int r = 1; r <= 4; ++r)
        for (int i = 0; i < 6 * r; ++i) {
            const float theta = cap * static_cast<float>(r) / 5.f, phi = 6.2831853f * (static_cast<float>(i) + 0.3f) / (6.f * r);
            pts.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
            insert.push_back(static_cast<std::uint32_t>(pts.size() - 1));
        }
    std::vector<Eigen::Vector2f> plane;
    for (const auto& p : pts) plane.emplace_back(p.x(), p.y());
    PatchInsertionOptions o;
    o.inPlane = false;
    const PatchInsertionReport r = insertIntoPatch(pts, plane, faces, 0, insert, o);
    EXPECT_EQ(r.inserted, insert.size());
    EXPECT_EQ(borderEdges(faces), static_cast<std::size_t>(m));
    for (const Triangle& t : faces) {
        const Eigen::Vector3f n = (pts[t[1]] - pts[t[0]]).cross(pts[t[2]] - pts[t[0]]);
        const Eigen::Vector3f centre = (pts[t[0]] + pts[t[1]] + pts[t[2]]) / 3.f;
        EXPECT_GT(n.dot(centre), 0.f);
        EXPECT_GT(centre.norm(), 0.97f);  // no face left across the cap (its chord: cos 30 = 0.866)
    }
}
