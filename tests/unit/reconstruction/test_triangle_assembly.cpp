// TriangleAssembly's gap pass drops islands: sets of fewer than 24 faces, joined through
// vertices, beside a surface of at least 2,400 (points one ring took differently from their
// neighbours). A small piece that touches the surface at one vertex, or two small pieces that
// share a vertex and together have 24 faces, are no islands.
#include "reconstruction/triangle_assembly.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace lithoscan;
using namespace lithoscan::recon;

namespace {

// Rings that propose exactly `faces`, each face by all three of its corners, as a pass's rings
// would (local_delaunay.h): every vertex's fan walked from face to face, counter-clockwise,
// with an open sector where the walk leaves the fan (a border, or where two pieces meet at
// the vertex).
LocalRings ringsOf(std::size_t vertices, const std::vector<Triangle>& faces) {
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> fan(vertices);  // face v -> a -> b
    for (const Triangle& t : faces)
        for (int k = 0; k < 3; ++k) fan[t[k]].emplace_back(t[(k + 1) % 3], t[(k + 2) % 3]);
    LocalRings rings;
    rings.offset.push_back(0);
    for (const auto& f : fan) {
        std::vector<bool> used(f.size(), false);
        auto unusedFrom = [&](std::uint32_t a) -> std::int64_t {
            for (std::size_t x = 0; x < f.size(); ++x)
                if (!used[x] && f[x].first == a) return static_cast<std::int64_t>(x);
            return -1;
        };
        for (std::size_t left = f.size(); left > 0;) {
            // A chain starts where no unused face ends (a border), or anywhere in a closed fan.
            std::size_t cur = f.size();
            for (std::size_t x = 0; x < f.size() && cur == f.size(); ++x) {
                if (used[x]) continue;
                bool ends = false;
                for (std::size_t y = 0; y < f.size(); ++y) ends = ends || (!used[y] && f[y].second == f[x].first);
                if (!ends) cur = x;
            }
            for (std::size_t x = 0; x < f.size() && cur == f.size(); ++x)
                if (!used[x]) cur = x;
            const std::uint32_t first = f[cur].first;
            rings.neighbor.push_back(first);
            for (;;) {
                used[cur] = true;
                --left;
                const std::uint32_t b = f[cur].second;
                const std::int64_t next = unusedFrom(b);
                rings.sectorOpen.push_back(0);
                if (next >= 0) {
                    rings.neighbor.push_back(b);
                    cur = static_cast<std::size_t>(next);
                    continue;
                }
                if (b != first) {  // the chain ends at a border: the sector after it is open
                    rings.neighbor.push_back(b);
                    rings.sectorOpen.push_back(1);
                }
                break;
            }
        }
        rings.offset.push_back(static_cast<std::uint32_t>(rings.neighbor.size()));
    }
    return rings;
}

// An assembly holding exactly `faces` (all three corners agree on each), as after a pass.
TriangleAssembly assemblyOf(const std::vector<Eigen::Vector3f>& points, const std::vector<Triangle>& faces) {
    TriangleAssembly a(points, std::vector<Eigen::Vector3f>(points.size(), Eigen::Vector3f::UnitZ()));
    std::vector<std::uint32_t> identity(points.size());
    for (std::uint32_t i = 0; i < identity.size(); ++i) identity[i] = i;
    a.addPass(ringsOf(points.size(), faces), identity, std::vector<float>(points.size(), 1e9f));
    return a;
}

struct Scene {
    std::vector<Eigen::Vector3f> points;
    std::vector<Triangle> faces;

    // An n x m grid of unit squares at the origin o (two faces a square); returns the id of its
    // first vertex. Corner (i, j) is vertex first + j (n + 1) + i.
    std::uint32_t grid(int n, int m, Eigen::Vector3f o) {
        const auto first = static_cast<std::uint32_t>(points.size());
        for (int j = 0; j <= m; ++j)
            for (int i = 0; i <= n; ++i) points.push_back(o + Eigen::Vector3f(float(i), float(j), 0.f));
        auto id = [&](int i, int j) { return first + static_cast<std::uint32_t>(j * (n + 1) + i); };
        for (int j = 0; j < m; ++j)
            for (int i = 0; i < n; ++i) {
                faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
                faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
            }
        return first;
    }
    // Renames vertex `from` to `to` in every face (glues two pieces at one vertex).
    void glue(std::uint32_t from, std::uint32_t to) {
        for (Triangle& t : faces)
            for (std::uint32_t& v : t)
                if (v == from) v = to;
    }
    std::size_t afterGapPass() const {
        TriangleAssembly a = assemblyOf(points, faces);
        EXPECT_EQ(a.triangleCount(), faces.size());
        a.closeSmallLoops(0);
        return a.takeTriangles().size();
    }
};

}  // namespace

TEST(TriangleAssembly, IslandsBesideALargeSurfaceGo) {
    Scene s;
    s.grid(40, 40, {0, 0, 0});  // 3,200 faces
    s.grid(2, 2, {0, 0, 5});    // 8 faces, floating: an island
    s.grid(3, 3, {10, 0, 5});   // 18 faces, floating: an island
    // 8 faces touching the surface's corner vertex 0 at their own corner: no island.
    const std::uint32_t touching = s.grid(2, 2, {-2, -2, 0});
    s.glue(touching + 2 * 3 + 2, 0);
    // Two pieces of 12 faces sharing a vertex, 24 together: no island.
    const std::uint32_t left = s.grid(3, 2, {20, 0, 8});
    const std::uint32_t right = s.grid(3, 2, {23, 2, 8});
    s.glue(right, left + 2 * 4 + 3);
    EXPECT_EQ(s.afterGapPass(), 3200u + 8u + 24u);
}

TEST(TriangleAssembly, NoIslandsAreCutBesideASmallSurface) {
    Scene s;
    s.grid(20, 20, {0, 0, 0});  // 800 faces, fewer than 100 islands' worth
    s.grid(2, 2, {0, 0, 5});
    EXPECT_EQ(s.afterGapPass(), 800u + 8u);
}

TEST(TriangleAssembly, SmallGapsStrungTogetherAtVerticesAreEachClosed) {
    // Six missing squares on a diagonal, each touching the next at a corner: one walk round
    // them has 24 edges, more than the limit of 10, but each square is a gap of 4.
    Scene s;
    const int n = 12;
    s.grid(n, n, {0, 0, 0});
    auto missing = [&](int i, int j) { return i == j && i >= 3 && i < 9; };
    std::vector<Triangle> kept;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            if (!missing(i, j)) {
                kept.push_back(s.faces[2 * (j * n + i)]);
                kept.push_back(s.faces[2 * (j * n + i) + 1]);
            }
    s.faces = kept;
    TriangleAssembly a = assemblyOf(s.points, s.faces);
    EXPECT_EQ(a.triangleCount(), s.faces.size());
    EXPECT_EQ(a.closeSmallLoops(10), 6u);
    EXPECT_EQ(a.takeTriangles().size(), 2u * n * n);
}

namespace {

// Faces whose normal points down (-z) in a flat grid oriented up: faces turned over.
std::size_t facesPointingDown(const std::vector<Eigen::Vector3f>& p, const std::vector<Triangle>& faces) {
    std::size_t up = 0, down = 0;
    for (const Triangle& t : faces) ((p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).z() > 0.f ? up : down) += 1;
    return std::min(up, down);
}

// A 10 x 10 grid whose vertex (5, 5) is pushed past its neighbours' edge by `shift`, so that
// faces of its fan lie the wrong way round, though oriented consistently with the rest; the
// vertices around it are on the seam of two layers. Returns the faces after the gap pass.
std::vector<Triangle> seamWithFacesTurnedOver(Eigen::Vector3f shift, TriangleAssembly::Counts* counts,
                                              std::size_t* downBefore) {
    Scene s;
    s.grid(10, 10, {0, 0, 0});
    const std::uint32_t moved = 5 * 11 + 5;
    s.points[moved] += shift;
    *downBefore = facesPointingDown(s.points, s.faces);
    std::vector<std::uint8_t> seam(s.points.size(), 0);
    for (int j = 3; j <= 7; ++j)
        for (int i = 3; i <= 7; ++i) seam[static_cast<std::size_t>(j * 11 + i)] = 1;
    TriangleAssembly a = assemblyOf(s.points, s.faces);
    EXPECT_EQ(a.triangleCount(), s.faces.size());
    a.closeSmallLoops(10, 120, seam);
    *counts = a.counts();
    return a.takeTriangles();
}

}  // namespace

TEST(TriangleAssembly, FacesTurnedOverOnTheSeamAreMended) {
    // Pushed across one edge of its fan: the face on that edge turns over, and either an
    // edge flip or taking the vertex out mends it. The surface stays one closed-off disc:
    // the same border, manifold, no face pointing down.
    for (const Eigen::Vector3f& shift : {Eigen::Vector3f(0.f, -1.3f, 0.f), Eigen::Vector3f(1.4f, 0.3f, 0.f),
                                        Eigen::Vector3f(-1.2f, -1.25f, 0.f)}) {
        TriangleAssembly::Counts counts;
        std::size_t downBefore = 0;
        const std::vector<Triangle> faces = seamWithFacesTurnedOver(shift, &counts, &downBefore);
        Scene reference;
        reference.grid(10, 10, {0, 0, 0});
        reference.points[5 * 11 + 5] += shift;
        EXPECT_GT(downBefore, 0u) << shift.transpose();
        EXPECT_EQ(facesPointingDown(reference.points, faces), 0u) << shift.transpose();
        EXPECT_GE(faces.size(), 198u - 2u) << shift.transpose();  // at most one vertex taken out
        EXPECT_EQ(counts.facesTurned + counts.cornersDropped > 0, true) << shift.transpose();
        std::printf("shift (%.2f %.2f): %zu down before, %zu turned, %zu corners dropped\n", shift.x(), shift.y(),
                    downBefore, counts.facesTurned, counts.cornersDropped);
    }
}
