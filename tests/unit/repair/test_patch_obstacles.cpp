// The obstacles of a hole's patch (patch_obstacles.h): which triangles the assembly must
// refuse next to the faces about a hole.
#include "repair/patch_obstacles.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "repair/self_intersection.h"

using namespace lithoscan;
using namespace lithoscan::repair;

namespace {

struct Scene {
    std::vector<Eigen::Vector3f> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    std::vector<Triangle> faces{{0, 1, 2}};
    std::vector<Eigen::Vector3f> up = std::vector<Eigen::Vector3f>(3, Eigen::Vector3f(0, 0, 1));
    std::uint32_t add(float x, float y, float z, Eigen::Vector3f n = Eigen::Vector3f(0, 0, 1)) {
        up.push_back(n);
        points.emplace_back(x, y, z);
        return static_cast<std::uint32_t>(points.size() - 1);
    }
};

std::array<Eigen::Vector3d, 3> at(const Scene& s, const Triangle& t) {
    return {s.points[t[0]].cast<double>(), s.points[t[1]].cast<double>(), s.points[t[2]].cast<double>()};
}

}  // namespace

TEST(PatchObstacles, ATriangleJustAboveAFaceLiesOverIt) {
    // Fig. 12's case: a triangle between points on either side of a spike passes just above
    // the spike's face. It cuts nothing in space, but lies over the face along the surface.
    Scene s;
    const Triangle over{s.add(0.2f, 0.2f, 0.05f), s.add(0.6f, 0.2f, 0.05f), s.add(0.2f, 0.6f, 0.05f)};
    const Triangle beside{s.add(2.f, 2.f, 0.f), s.add(3.f, 2.f, 0.f), s.add(2.f, 3.f, 0.f)};
    const Triangle high{s.add(0.2f, 0.2f, 0.5f), s.add(0.4f, 0.2f, 0.5f), s.add(0.2f, 0.4f, 0.5f)};  // 0.5 off, edges 0.28
    const PatchObstacles o(s.points, s.up, s.faces, 1.f);
    EXPECT_FALSE(facesIntersect(over, at(s, over), s.faces[0], at(s, s.faces[0])));
    EXPECT_TRUE(o.cuts(over));
    EXPECT_FALSE(o.cuts(beside));
    EXPECT_FALSE(o.cuts(high));
}

TEST(PatchObstacles, TheOtherSideOfAThinBladeIsNoObstacle) {
    // A patch at a thin blade's margin: the face is the blade's lower side (facing -z), the
    // triangle lies just above it on the upper side (facing +z). Only the test in space counts.
    Scene s;
    s.faces = {{0, 2, 1}};
    s.up.assign(3, Eigen::Vector3f(0, 0, -1));
    const Eigen::Vector3f z(0, 0, 1);
    const Triangle upper{s.add(0.2f, 0.2f, 0.05f, z), s.add(0.6f, 0.2f, 0.05f, z), s.add(0.2f, 0.6f, 0.05f, z)};
    const PatchObstacles o(s.points, s.up, s.faces, 1.f);
    EXPECT_FALSE(o.cuts(upper));
    s.faces = {{0, 1, 2}};  // the same triangle over a face of its own side: lain over
    const PatchObstacles same(s.points, s.up, s.faces, 1.f);
    EXPECT_TRUE(same.cuts(upper));
}

TEST(PatchObstacles, NeighboursAcrossAnEdgeOrAVertex) {
    Scene s;
    const std::uint32_t far = s.add(1.f, 1.f, 0.f), in = s.add(0.2f, 0.2f, 0.01f), out = s.add(-0.5f, -0.2f, 0.f);
    const PatchObstacles o(s.points, s.up, s.faces, 1.f);
    EXPECT_FALSE(o.cuts({1, far, 2}));  // across the edge 1-2: the surface goes on
    EXPECT_TRUE(o.cuts({1, 2, in}));    // on the same edge, folded back over the face
    // Sharing vertex 0 and reaching into the face: an obstacle unless the caller's sector test
    // at vertex 0 has seen it (the assembly's proposals).
    const Triangle fan{0, in, out};
    EXPECT_TRUE(o.cuts(fan));
    EXPECT_FALSE(o.cuts(fan, true));
}

TEST(PatchObstacles, ThroughTheFaceAndAcrossACrease) {
    Scene s;
    // Standing up through the face's middle: cuts it in space.
    const Triangle through{s.add(0.2f, 0.2f, -0.5f), s.add(0.3f, 0.2f, 0.5f), s.add(0.25f, 0.3f, 0.5f)};
    // Standing up beside the edge 1-2, on the far side (a face of the other side of a crease).
    const Triangle crease{s.add(0.8f, 0.8f, 0.f), s.add(0.8f, 0.8f, 0.5f), s.add(1.f, 0.6f, 0.3f)};
    const PatchObstacles o(s.points, s.up, s.faces, 1.f);
    EXPECT_TRUE(o.cuts(through));
    EXPECT_FALSE(o.cuts(crease));
}
