// Steps (1)-(5) of the seed paper's hole filling on shapes whose answer is plain: holes in a
// flat grid, circles and a C-shaped contour.
#include "repair/vertex_coupling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mesh/mesh_stats.h"
#include "repair/couple_curve.h"
#include "repair/fill_holes.h"
#include "repair/hole_detection.h"
#include "repair/self_intersection.h"

using namespace lithoscan;
using namespace lithoscan::repair;

namespace {

std::vector<Eigen::Vector3f> circle(std::size_t n, float r) {
    std::vector<Eigen::Vector3f> p;
    for (std::size_t i = 0; i < n; ++i) {
        const float a = 2.f * std::numbers::pi_v<float> * static_cast<float>(i) / static_cast<float>(n);
        p.emplace_back(r * std::cos(a), r * std::sin(a), 0.f);
    }
    return p;
}

// A flat n x n grid of unit squares (two triangles each) in z = 0, counter-clockwise from +z,
// without the faces whose centre satisfies cut.
template <class Cut>
IndexedMesh grid(int n, Cut cut) {
    IndexedMesh m;
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x) m.vertices.addPoint(Eigen::Vector3f(float(x), float(y), 0.f));
    auto id = [&](int x, int y) { return static_cast<std::uint32_t>(y * (n + 1) + x); };
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            if (cut(x + 0.5f, y + 0.5f)) continue;
            m.triangles.push_back({id(x, y), id(x + 1, y), id(x + 1, y + 1)});
            m.triangles.push_back({id(x, y), id(x + 1, y + 1), id(x, y + 1)});
        }
    return m;
}

}  // namespace

TEST(VertexCoupling, InitialPointIsFarthestFromTheMassCentre) {
    auto p = circle(12, 5.f);
    p[7] *= 1.5f;
    EXPECT_EQ(initialPoint(p), 7u);
}

TEST(VertexCoupling, TwoSetsOfCouplesAcrossTheHole) {
    // Nine border vertices a0..a8 as in Fig. 6, a0 at index 3 of the loop.
    const auto couples = vertexCouples(9, 3);
    // Set 1: (a1,a8) (a2,a7) (a3,a6) (a4,a5)->neighbours, left out; set 2: (a0,a8) neighbours,
    // (a1,a7) (a2,a6) (a3,a5).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> expected{{4, 2}, {5, 1}, {6, 0}, {4, 1}, {5, 0}, {6, 8}};
    EXPECT_EQ(couples, expected);
}

TEST(VertexCoupling, NewPointsFillACircleEvenly) {
    const auto loop = circle(64, 10.f);
    const CouplingResult r = couplePoints(loop);
    const float l = r.meanEdgeLength;
    EXPECT_NEAR(l, 2 * 10 * std::sin(std::numbers::pi_v<float> / 64), 1e-4f);
    // Area of the disc over the area a point covers at spacing about l: within a factor 2.
    const double expected = std::numbers::pi * 100 / (l * l);
    EXPECT_GT(r.newPoints.size(), expected / 2);
    EXPECT_LT(r.newPoints.size(), expected * 2);
    for (std::size_t i = 0; i < r.newPoints.size(); ++i) {
        EXPECT_LT(r.newPoints[i].head<2>().norm(), 10.f);
        EXPECT_NEAR(r.newPoints[i].z(), 0.f, 1e-5f);
        for (const auto& q : loop) EXPECT_GE((r.newPoints[i] - q).norm(), 0.5f * l - 1e-5f);
        for (std::size_t j = 0; j < i; ++j) EXPECT_GE((r.newPoints[i] - r.newPoints[j]).norm(), 0.5f * l - 1e-5f);
    }
}

TEST(VertexCoupling, CandidatesFollowTheBordersTangentPlanes) {
    // A hole in a sphere of radius 10: its border the circle of latitude 30 degrees from the
    // pole, the normals radial. The paper's straight couples put the candidates in the
    // border's plane, up to 1.3 mm inside the sphere; the couple curves keep them on it.
    const float R = 10.f, polar = 30.f * std::numbers::pi_v<float> / 180.f;
    std::vector<Eigen::Vector3f> loop, normals;
    for (const Eigen::Vector3f& p : circle(64, R * std::sin(polar))) {
        loop.push_back(p + Eigen::Vector3f(0, 0, R * std::cos(polar)));
        normals.push_back(loop.back().normalized());
    }
    const CouplingResult flat = couplePoints(loop);
    const CouplingResult curved = couplePoints(loop, {}, normals);
    float flatWorst = 0, curvedWorst = 0;
    for (const auto& p : flat.newPoints) flatWorst = std::max(flatWorst, std::abs(p.norm() - R));
    for (const auto& p : curved.newPoints) curvedWorst = std::max(curvedWorst, std::abs(p.norm() - R));
    EXPECT_GT(flatWorst, 1.f);
    EXPECT_LT(curvedWorst, 0.1f);  // L^4 / (128 R^3) for the longest couple, L = 10
    EXPECT_GT(curved.newPoints.size(), flat.newPoints.size() / 2);
    // A border on a plane: the curves are the paper's segments (to rounding).
    const auto disc = circle(64, 10.f);
    const std::vector<Eigen::Vector3f> up(disc.size(), Eigen::Vector3f(0, 0, 1));
    const auto onPlane = couplePoints(disc, {}, up).newPoints, paper = couplePoints(disc).newPoints;
    ASSERT_EQ(onPlane.size(), paper.size());
    for (std::size_t i = 0; i < paper.size(); ++i) EXPECT_LT((onPlane[i] - paper[i]).norm(), 1e-4f);
}

TEST(VertexCoupling, ACoupleCurveAcrossAQuarterTurnStaysOnTheArc) {
    // The pot fragment's rounded break under Fig. 9's largest holes: the surface turns by 90
    // degrees between a couple's ends (radius 3). Tangents of the chord's length sagged 0.043 R
    // midway (0.13 mm here); the tangents of the Bezier circle keep the curve within 3e-4 R.
    const float R = 3.f, half = std::numbers::pi_v<float> / 4;
    const Eigen::Vector3f a(-R * std::sin(half), 0.f, R * std::cos(half)), b(R * std::sin(half), 0.f, R * std::cos(half));
    const CoupleCurve curve(a, a.normalized(), b, b.normalized(), Eigen::Vector3f::UnitZ());
    ASSERT_FALSE(curve.straight());
    float worst = 0.f;
    for (int i = 0; i <= 20; ++i) worst = std::max(worst, std::abs(curve.at(static_cast<float>(i) / 20.f).norm() - R));
    EXPECT_LT(worst, 5e-4f * R);
}

TEST(VertexCoupling, NoPointsOutsideANonConvexContour) {
    // A C: the outer arc, then back along the inner arc; its mouth opens towards -x.
    std::vector<Eigen::Vector3f> loop;
    const float pi = std::numbers::pi_v<float>;
    for (int i = 0; i <= 40; ++i) {
        const float a = -0.75f * pi + 1.5f * pi * static_cast<float>(i) / 40.f;
        loop.emplace_back(6.f * std::cos(a), 6.f * std::sin(a), 0.f);
    }
    for (int i = 40; i >= 0; --i) {
        const float a = -0.75f * pi + 1.5f * pi * static_cast<float>(i) / 40.f;
        loop.emplace_back(3.f * std::cos(a), 3.f * std::sin(a), 0.f);
    }
    const CouplingResult r = couplePoints(loop);
    EXPECT_GT(r.newPoints.size(), 20u);
    for (const auto& p : r.newPoints) {
        const float rr = p.head<2>().norm();
        EXPECT_GT(rr, 3.f);
        EXPECT_LT(rr, 6.f);
    }
}

TEST(HoleDetection, FindsEachLoopWithItsFigures) {
    IndexedMesh m = grid(20, [](float x, float y) {
        return (std::abs(x - 5) < 2 && std::abs(y - 5) < 2) || (std::abs(x - 14) < 1 && std::abs(y - 14) < 3);
    });
    const auto holes = findHoles(m);
    ASSERT_EQ(holes.size(), 3u);  // the outer border and the two holes
    std::vector<std::size_t> edges;
    for (const auto& h : holes) edges.push_back(h.edges());
    std::sort(edges.begin(), edges.end());
    EXPECT_EQ(edges, (std::vector<std::size_t>{16, 16, 80}));
    for (const auto& h : holes) {
        EXPECT_NEAR(h.meanEdgeLength, 1.0, 1e-9);
        if (h.edges() == 80) EXPECT_NEAR(h.diameter, 20 * std::sqrt(2.0), 1e-4);
        else if (h.diameter < 5.7) EXPECT_NEAR(h.diameter, std::sqrt(32.0), 1e-4);
        else EXPECT_NEAR(h.diameter, std::sqrt(40.0), 1e-4);
    }
}

TEST(HoleDetection, ABorderVertexWhoseSumCollidesIsStillFound) {
    // The border pass sums 16-bit hashes (the top half of lowbias32): a vertex whose gap lies
    // between two neighbours with the same 16-bit hash sums to zero and is missed. Its border
    // neighbours see that, and the pass is done again with 32-bit sums. A fan about vertex 0
    // with one gap, between vertices a and b chosen so that their hashes collide: the one loop
    // is found, through vertex 0.
    auto top16 = [](std::uint32_t x) {
        x ^= x >> 16;
        x *= 0x7feb352du;
        x ^= x >> 15;
        x *= 0x846ca68bu;
        return (x ^ (x >> 16)) >> 16;
    };
    std::vector<std::uint32_t> seen(1u << 16, 0);
    std::uint32_t a = 0, b = 0;
    for (std::uint32_t v = 5; b == 0; ++v) {
        const std::uint32_t h = top16(v);
        if (seen[h]) a = seen[h], b = v;
        else seen[h] = v;
    }
    IndexedMesh m;
    m.vertices = PointCloud(b + 1);
    // Vertex 0 in the middle; the ring a, 1, 2, 3, 4, b about it, the gap between b and a.
    const std::uint32_t ring[] = {a, 1, 2, 3, 4, b};
    m.vertices.setPosition(0, Eigen::Vector3f::Zero());
    for (int i = 0; i < 6; ++i) {
        const float t = 0.9f * std::numbers::pi_v<float> * static_cast<float>(i) / 3.f;
        m.vertices.setPosition(ring[i], Eigen::Vector3f(std::cos(t), std::sin(t), 0.f));
    }
    for (int i = 0; i < 5; ++i) m.triangles.push_back({0, ring[i], ring[i + 1]});
    const auto holes = findHoles(m);
    ASSERT_EQ(holes.size(), 1u);
    EXPECT_EQ(holes[0].edges(), 7u);
    EXPECT_NE(std::find(holes[0].loop.begin(), holes[0].loop.end(), 0u), holes[0].loop.end());
}

// Issue 4, "no self-intersections": a thin face poking into a round hole from its border (14
// degrees at its tip, 4 units long), about which the patch must turn through nearly a full
// circle. The rings of the new points do not see the spike: two points on either side of it
// were each other's neighbours, their triangle lay over it, and the minimum-area closing of
// the gap left round the tip folded a face onto it (23 pairs in one plane, 3 units of area too
// much, a face turned over). The faces about the hole are obstacles now (patch_obstacles.h).
TEST(FillHoles, ASpikeIntoTheHoleIsFilledWithoutOverlaps) {
    IndexedMesh m = grid(30, [](float x, float y) {
        const float dx = x - 15, dy = y - 15;
        return dx * dx + dy * dy < 64;
    });
    const auto id = [](int x, int y) { return static_cast<std::uint32_t>(y * 31 + x); };
    const auto apex = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.addPoint(Eigen::Vector3f(19.f, 15.5f, 0.f));
    m.triangles.push_back({id(23, 15), id(23, 16), apex});
    HoleFillingOptions o;
    o.maxHoleEdges = 100;  // the grid's outer border stays open
    const HoleFillingReport r = fillHoles(m, o);
    EXPECT_EQ(r.holesFilled, 1u);
    std::vector<std::uint32_t> added;
    for (std::uint32_t f = 0; f < m.triangles.size(); ++f)
        if (m.faceLabels[f] == kLabelFilled) added.push_back(f);
    EXPECT_EQ(findSelfIntersections(m, added).pairs, 0u);
    const MeshStats s = computeMeshStats(m);
    EXPECT_NEAR(s.area, 900.0, 1e-2);  // the patch covers the hole and nothing more
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    EXPECT_EQ(s.inconsistentEdges, 0u);
    for (std::uint32_t f : added) {
        const Triangle& t = m.triangles[f];
        const Eigen::Vector3f n = (m.vertices.position(t[1]) - m.vertices.position(t[0]))
                                      .cross(m.vertices.position(t[2]) - m.vertices.position(t[0]));
        EXPECT_GT(n.z(), 0.f);
    }
}

TEST(FillHoles, FlatHoleIsClosedInItsPlane) {
    IndexedMesh m = grid(30, [](float x, float y) {
        const float dx = x - 15, dy = y - 15;
        return dx * dx + dy * dy < 64 && !(dx < -2 && std::abs(dy) < 2);  // a disc with a notch: not convex
    });
    HoleFillingOptions o;
    o.maxHoleEdges = 100;  // the grid's outer border (120 edges) stays open
    const std::size_t unused = computeMeshStats(m).isolatedVertices;  // the grid's vertices in the hole
    const HoleFillingReport r = fillHoles(m, o);
    EXPECT_EQ(r.holesFound, 2u);
    EXPECT_EQ(r.holesTooLarge, 1u);
    EXPECT_EQ(r.holesFilled, 1u);
    EXPECT_GT(r.newPoints, 100u);
    const MeshStats s = computeMeshStats(m);
    EXPECT_EQ(s.boundaryLoops, 1u);
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    EXPECT_EQ(s.inconsistentEdges, 0u);
    EXPECT_EQ(s.isolatedVertices, unused);
    EXPECT_NEAR(s.area, 900.0, 1e-2);  // the patch covers the hole exactly, nothing overlaps
    for (std::size_t v = 0; v < m.vertices.size(); ++v) EXPECT_NEAR(m.vertices.position(v).z(), 0.f, 1e-5f);
    std::vector<std::uint32_t> added;
    for (std::uint32_t f = 0; f < m.triangles.size(); ++f)
        if (m.faceLabels[f] == kLabelFilled) added.push_back(f);
    EXPECT_EQ(findSelfIntersections(m, added).pairs, 0u);
    // Every new face turns like the grid (+z).
    for (std::uint32_t f : added) {
        const Triangle& t = m.triangles[f];
        const Eigen::Vector3f n = (m.vertices.position(t[1]) - m.vertices.position(t[0]))
                                      .cross(m.vertices.position(t[2]) - m.vertices.position(t[0]));
        EXPECT_GT(n.z(), 0.f);
    }
}
