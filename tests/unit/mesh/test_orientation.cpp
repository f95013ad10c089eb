// makeOrientationConsistent: both ways of giving the faces' neighbours (sorted edges, and the
// faces across each edge as the reconstruction finds them) flip the same faces, report a
// non-orientable strip's conflict, and give each face its part.
#include "mesh/orientation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>

using namespace lithoscan;

namespace {

// An n x m grid of unit squares, two triangles each, vertex ids from `first`.
std::vector<Triangle> grid(int n, int m, std::uint32_t first = 0) {
    std::vector<Triangle> f;
    auto id = [&](int i, int j) { return first + static_cast<std::uint32_t>(j * (n + 1) + i); };
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < n; ++i) {
            f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return f;
}

// A strip of n squares whose ends are glued with a half twist.
std::vector<Triangle> moebius(int n) {
    std::vector<Triangle> f;
    auto top = [&](int i) { return static_cast<std::uint32_t>(i % n); };
    auto bottom = [&](int i) { return static_cast<std::uint32_t>(n + i % n); };
    for (int i = 0; i < n; ++i) {
        std::uint32_t a = top(i), b = bottom(i), c = top(i + 1), d = bottom(i + 1);
        if (i == n - 1) std::swap(c, d);  // the twist
        f.push_back({a, c, d});
        f.push_back({a, d, b});
    }
    return f;
}

// across[3 f + k] as the reconstruction gives it, found here by brute force.
std::vector<std::uint32_t> acrossOf(const std::vector<Triangle>& faces) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edgeFaces;
    for (std::uint32_t f = 0; f < faces.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = faces[f][k], b = faces[f][(k + 1) % 3];
            edgeFaces[{std::min(a, b), std::max(a, b)}].push_back(f);
        }
    std::vector<std::uint32_t> across(3 * faces.size());
    for (std::uint32_t f = 0; f < faces.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = faces[f][k], b = faces[f][(k + 1) % 3];
            const auto& on = edgeFaces[{std::min(a, b), std::max(a, b)}];
            across[3 * f + k] = on.size() == 1 ? kNoFace : on.size() == 2 ? (on[0] == f ? on[1] : on[0]) : kManyFaces;
        }
    return across;
}

void flipSome(std::vector<Triangle>& faces, unsigned seed) {
    std::mt19937 rng(seed);
    for (Triangle& t : faces)
        if (rng() % 2) std::swap(t[1], t[2]);
}

// Edges of two faces that both run the same way.
std::size_t disagreeingEdges(const std::vector<Triangle>& faces) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const Triangle& t : faces)
        for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
    std::size_t n = 0;
    for (const auto& [e, count] : directed) n += count > 1 ? 1 : 0;
    return n;
}

}  // namespace

TEST(Orientation, BothNeighbourFormsFlipTheSameFaces) {
    std::vector<Triangle> a = grid(30, 20);
    flipSome(a, 7);
    std::vector<Triangle> b = a;
    const OrientationReport ra = makeOrientationConsistent(a);
    std::vector<std::uint32_t> part;
    const OrientationReport rb = makeOrientationConsistent(b, acrossOf(b), &part);
    EXPECT_EQ(a, b);
    EXPECT_EQ(disagreeingEdges(a), 0u);
    EXPECT_EQ(ra.components, 1u);
    EXPECT_EQ(rb.components, 1u);
    EXPECT_EQ(ra.flippedFaces, rb.flippedFaces);
    EXPECT_GT(ra.flippedFaces, 0u);
    EXPECT_EQ(ra.conflictingEdges, 0u);
    EXPECT_EQ(rb.conflictingEdges, 0u);
    EXPECT_EQ(ra.borderHalfEdges, rb.borderHalfEdges);
    EXPECT_EQ(ra.borderHalfEdges.size(), 2u * (30 + 20));
    EXPECT_EQ(part, std::vector<std::uint32_t>(a.size(), 0u));
}

TEST(Orientation, AHalfTwistIsReportedAsAConflict) {
    std::vector<Triangle> a = moebius(12);
    flipSome(a, 3);
    std::vector<Triangle> b = a;
    const OrientationReport ra = makeOrientationConsistent(a);
    const OrientationReport rb = makeOrientationConsistent(b, acrossOf(b));
    EXPECT_EQ(ra.conflictingEdges, 1u);
    EXPECT_EQ(rb.conflictingEdges, 1u);
    // Where the seam lands depends on the order the flood meets the faces, which the two
    // forms give differently.
    EXPECT_EQ(ra.conflictingFaces.size(), 2u);
    EXPECT_EQ(rb.conflictingFaces.size(), 2u);
    EXPECT_EQ(disagreeingEdges(a), 1u);
    EXPECT_EQ(disagreeingEdges(b), 1u);
}

TEST(Orientation, EachFaceGetsItsPart) {
    // Two grids, the second's faces first, and a fan that touches the first grid at one vertex
    // only (parts join through edges, so it is a part of its own).
    std::vector<Triangle> faces = grid(4, 4, 100);
    const std::size_t second = faces.size();
    const std::vector<Triangle> first = grid(5, 3);
    faces.insert(faces.end(), first.begin(), first.end());
    faces.push_back({0, 200, 201});
    flipSome(faces, 11);
    std::vector<std::uint32_t> part;
    const OrientationReport r = makeOrientationConsistent(faces, acrossOf(faces), &part);
    EXPECT_EQ(r.components, 3u);
    for (std::size_t f = 0; f < faces.size(); ++f) {
        const std::uint32_t expected = f < second ? 0u : f + 1 < faces.size() ? 1u : 2u;
        EXPECT_EQ(part[f], expected) << "face " << f;
    }
    EXPECT_EQ(disagreeingEdges(faces), 0u);
}

namespace {

// A 30 x 30 grid in the plane whose 2 x 2 squares at (14, 14) are cut out and the hole's
// border glued to itself across the middle (each border vertex to the one opposite): a
// cross-cap, a twist at one spot of an otherwise flat surface.
struct CrossCap {
    std::vector<Eigen::Vector3f> points;
    std::vector<Triangle> faces;
    CrossCap() {
        const int n = 30;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) points.emplace_back(float(i), float(j), 0.f);
        auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
        for (Triangle t : grid(n, n)) {
            const Eigen::Vector3f c = (points[t[0]] + points[t[1]] + points[t[2]]) / 3.f;
            if (c.x() > 14.f && c.x() < 16.f && c.y() > 14.f && c.y() < 16.f) continue;
            faces.push_back(t);
        }
        // The hole's border, counter-clockwise from (14, 14): 8 vertices; v[i + 4] becomes v[i].
        const std::uint32_t v[8] = {id(14, 14), id(15, 14), id(16, 14), id(16, 15),
                                    id(16, 16), id(15, 16), id(14, 16), id(14, 15)};
        for (Triangle& t : faces)
            for (std::uint32_t& c : t)
                for (int i = 0; i < 4; ++i)
                    if (c == v[i + 4]) c = v[i];
    }
};

std::vector<Triangle> without(const std::vector<Triangle>& faces, const std::vector<std::uint32_t>& ascending) {
    std::vector<Triangle> rest;
    for (std::uint32_t f = 0; f < faces.size(); ++f)
        if (!std::binary_search(ascending.begin(), ascending.end(), f)) rest.push_back(faces[f]);
    return rest;
}

}  // namespace

TEST(Orientation, ATwistIsCutWhereItIsNotWhereTheFloodMeetsItself) {
    // Without positions the faces that disagree lie wherever the flood's fronts meet, a line
    // from the twist across the flat grid; with them, the few faces at the twist are cut, and
    // everything else orients.
    const CrossCap cap;
    std::vector<Triangle> plain = cap.faces, located = cap.faces;
    const OrientationReport rp = makeOrientationConsistent(plain, acrossOf(plain));
    const OrientationReport rl = makeOrientationConsistent(located, acrossOf(located), nullptr, cap.points);
    EXPECT_GT(rp.conflictingEdges, 0u);
    EXPECT_GT(rl.twistedFaces, 0u);
    EXPECT_LE(rl.conflictingFaces.size(), 12u);
    EXPECT_LT(rl.conflictingFaces.size(), rp.conflictingFaces.size());
    for (std::uint32_t f : rl.conflictingFaces) {  // all at the cross-cap, in the middle
        const Eigen::Vector3f c = (cap.points[located[f][0]] + cap.points[located[f][1]] + cap.points[located[f][2]]) / 3.f;
        EXPECT_LT((c - Eigen::Vector3f(15.f, 15.f, 0.f)).norm(), 3.f) << "face " << f;
    }
    std::vector<Triangle> rest = without(located, rl.conflictingFaces);
    EXPECT_EQ(disagreeingEdges(rest), 0u);
    std::printf("plain flood: %zu faces disagree; with positions: %zu cut (%zu at twists)\n", rp.conflictingFaces.size(),
                rl.conflictingFaces.size(), rl.twistedFaces);
}

TEST(Orientation, PartsThatSpanBlocksAreFloodedAsOne) {
    // The flood runs in blocks of 65,536 faces and joins the pieces across the blocks' seams:
    // a grid of 40,000 faces in shuffled order (pieces of one face or a few, seams everywhere)
    // and a second grid whose faces alternate with it come out as two parts, each consistent,
    // each oriented as its lowest face came, numbered by their lowest faces.
    std::vector<Triangle> a = grid(200, 100), b = grid(150, 100, 1'000'000);
    std::mt19937 rng(5);
    std::shuffle(a.begin(), a.end(), rng);
    std::vector<Triangle> faces;
    std::vector<std::uint32_t> expected;
    for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
        if (i < b.size()) {
            faces.push_back(b[i]);
            expected.push_back(0);
        }
        if (i < a.size()) {
            faces.push_back(a[i]);
            expected.push_back(1);
        }
    }
    flipSome(faces, 13);
    const Triangle firstOfB = faces[0], firstOfA = faces[1];
    std::vector<std::uint32_t> part;
    const OrientationReport r = makeOrientationConsistent(faces, acrossOf(faces), &part);
    EXPECT_EQ(r.components, 2u);
    EXPECT_EQ(r.conflictingEdges, 0u);
    EXPECT_EQ(disagreeingEdges(faces), 0u);
    EXPECT_EQ(faces[0], firstOfB);
    EXPECT_EQ(faces[1], firstOfA);
    EXPECT_EQ(part, expected);
}

TEST(Orientation, AHalfTwistAcrossBlocksIsOneConflict) {
    std::vector<Triangle> a = moebius(40'000);  // 80,000 faces: two blocks
    flipSome(a, 17);
    const OrientationReport r = makeOrientationConsistent(a, acrossOf(a));
    EXPECT_EQ(r.conflictingEdges, 1u);
    EXPECT_EQ(disagreeingEdges(a), 1u);
}
