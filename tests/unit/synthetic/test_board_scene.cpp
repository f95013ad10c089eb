// Board scenes: no overlaps, gaps, close pairs, on the board, lying stably on the glass.
#include <set>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "base/error.h"
#include "mesh_checks.h"
#include "synthetic/board_scene.h"
#include "synthetic/scene_json.h"
#include "synthetic/stable_pose.h"

using namespace lithoscan;
using namespace lithoscan::synth;

namespace {

const BoardScene& scene() {
    static const BoardScene s = [] {
        BoardOptions o;
        o.artifacts = 40;
        o.seed = 3;
        o.closePairs = 3;
        o.closeGap = 2.0;
        o.targetEdge = 0.8;  // keeps the test quick; placement is exact at any resolution
        return makeBoardScene(o);
    }();
    return s;
}

bool isClosePair(const BoardScene& s, int a, int b) {
    for (const ClosePair& p : s.closePairs) {
        if ((p.a == a && p.b == b) || (p.a == b && p.b == a)) return true;
    }
    return false;
}

void expectGapsAndBoard(const BoardScene& s) {
    for (const SceneArtifact& a : s.artifacts) {
        ASSERT_GE(a.footprint.size(), 3u);
        for (const auto& p : a.footprint) {
            EXPECT_GE(p.x(), s.border - 1e-9);
            EXPECT_LE(p.x(), s.boardWidth - s.border + 1e-9);
            EXPECT_GE(p.y(), s.border - 1e-9);
            EXPECT_LE(p.y(), s.boardDepth - s.border + 1e-9);
        }
    }
    for (std::size_t i = 0; i < s.artifacts.size(); ++i) {
        for (std::size_t j = i + 1; j < s.artifacts.size(); ++j) {
            const double d = footprintDistance(s.artifacts[i].footprint, s.artifacts[j].footprint);
            if (isClosePair(s, static_cast<int>(i), static_cast<int>(j))) continue;
            ASSERT_GE(d, s.minGap - 1e-9) << i << " " << j;
        }
    }
    std::set<int> members;
    for (const ClosePair& p : s.closePairs) {
        EXPECT_LT(p.a, p.b);
        EXPECT_TRUE(members.insert(p.a).second && members.insert(p.b).second);  // disjoint pairs
        const double d = footprintDistance(s.artifacts[static_cast<std::size_t>(p.a)].footprint,
                                           s.artifacts[static_cast<std::size_t>(p.b)].footprint);
        EXPECT_NEAR(d, p.gap, 1e-9);
        EXPECT_NEAR(p.gap, s.closeGap, 1e-6);
    }
}

}  // namespace

TEST(SyntheticBoardScene, ToolsKeepTheirGapsAndStayOnTheBoard) {
    const BoardScene& s = scene();
    ASSERT_EQ(s.artifacts.size(), 40u);
    EXPECT_EQ(s.closePairs.size(), 3u);
    for (std::size_t i = 0; i < s.artifacts.size(); ++i) EXPECT_EQ(s.artifacts[i].id, static_cast<int>(i));
    expectGapsAndBoard(s);
}

TEST(SyntheticBoardScene, PosedMeshesLieStablyOnTheGlassInsideTheirFootprints) {
    const BoardScene& s = scene();
    for (std::size_t i = 0; i < s.artifacts.size(); ++i) {
        SCOPED_TRACE("artifact " + std::to_string(i));
        const StoneTool tool = posedArtifact(s, i);
        const IndexedMesh& m = tool.mesh;
        EXPECT_EQ(test::checkTopology(m).boundaryEdges, 0u);
        EXPECT_GT(test::checkTopology(m).volume, 0.0);  // a rotation keeps it outward
        // Touching the glass, above it.
        const Aabb box = m.vertices.bounds();
        EXPECT_NEAR(box.min.z(), 0.0, 1e-3);
        // The footprint is exactly that of this mesh.
        std::vector<Eigen::Vector2d> projected;
        std::vector<Eigen::Vector2d> contact;
        for (std::size_t v = 0; v < m.vertices.size(); ++v) {
            const Eigen::Vector3d p = m.vertices.position(v).cast<double>();
            projected.push_back(p.head<2>());
            if (p.z() < 1e-3) contact.push_back(p.head<2>());
        }
        const Footprint hull = convexHull2d(projected);
        EXPECT_NEAR(footprintArea(hull), footprintArea(s.artifacts[i].footprint), 1e-3 * footprintArea(hull));
        for (const auto& p : hull) {
            double nearest = 1e300;
            for (const auto& q : s.artifacts[i].footprint) nearest = std::min(nearest, (p - q).norm());
            EXPECT_LT(nearest, 1e-3);
        }
        // Stable: the centre of mass is above the convex hull of the points on the glass.
        ASSERT_GE(contact.size(), 3u);
        const Footprint support = convexHull2d(contact);
        const Eigen::Vector2d c = massProperties(m).centreOfMass.head<2>();
        for (std::size_t k = 0; k < support.size(); ++k) {
            const Eigen::Vector2d a = support[k], b = support[(k + 1) % support.size()];
            EXPECT_GE((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x(), 0.0);
        }
        // The ground truth moved with the mesh.
        for (const EdgeAngleSample& e : tool.margin) EXPECT_EQ(e.position, m.vertices.position(e.vertex));
    }
}

TEST(SyntheticBoardScene, DeterministicForTheSameOptions) {
    BoardOptions o;
    o.artifacts = 12;
    o.seed = 9;
    o.closePairs = 1;
    o.targetEdge = 1.2;
    const BoardScene a = makeBoardScene(o), b = makeBoardScene(o);
    EXPECT_EQ(sceneToJson(a), sceneToJson(b));
    {
        const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        EXPECT_EQ(sceneToJson(makeBoardScene(o)), sceneToJson(a));  // whatever the thread count
    }
    o.seed = 10;
    EXPECT_NE(sceneToJson(a), sceneToJson(makeBoardScene(o)));
}

TEST(SyntheticBoardScene, ThreeHundredToolsFit) {
    BoardOptions o;
    o.artifacts = 300;
    o.seed = 1;
    o.closePairs = 5;
    o.targetEdge = 1.0;
    const BoardScene s = makeBoardScene(o);
    ASSERT_EQ(s.artifacts.size(), 300u);
    expectGapsAndBoard(s);
    for (const SceneArtifact& a : s.artifacts) {
        EXPECT_GE(a.tool.length, kMinToolLength);
        EXPECT_LE(a.tool.length, kMaxToolLength);
    }
}

TEST(SyntheticBoardScene, OptionsAreHonoured) {
    BoardOptions o;
    o.artifacts = 10;
    o.seed = 4;
    o.types = {ToolType::Knife, ToolType::Scraper};
    o.minGap = 25.0;
    o.border = 40.0;
    o.minLength = 30.0;
    o.maxLength = 50.0;
    o.targetEdge = 1.2;
    const BoardScene s = makeBoardScene(o);
    expectGapsAndBoard(s);
    EXPECT_EQ(s.minGap, 25.0);
    for (const SceneArtifact& a : s.artifacts) {
        EXPECT_TRUE(a.tool.type == ToolType::Knife || a.tool.type == ToolType::Scraper);
        EXPECT_GE(a.tool.length, 30.0);
        EXPECT_LE(a.tool.length, 50.0);
    }
}

TEST(SyntheticBoardScene, TooManyToolsIsAClearError) {
    BoardOptions o;
    o.artifacts = 3000;
    try {
        makeBoardScene(o);
        FAIL() << "3000 tools do not fit";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("do not fit"), std::string::npos) << e.what();
    }
    o.artifacts = 4;
    o.closePairs = 3;
    EXPECT_THROW(makeBoardScene(o), InvalidArgument);
    o.closePairs = 0;
    o.minGap = -1.0;
    EXPECT_THROW(makeBoardScene(o), InvalidArgument);
}

TEST(SyntheticBoardScene, BoardMeshCarriesArtifactIdsAndScarLabels) {
    BoardOptions o;
    o.artifacts = 6;
    o.seed = 2;
    o.targetEdge = 1.2;
    const BoardScene s = makeBoardScene(o);
    const BoardMesh board = makeBoardMesh(s);
    ASSERT_EQ(board.faceArtifact.size(), board.mesh.triangles.size());
    ASSERT_EQ(board.mesh.faceLabels.size(), board.mesh.triangles.size());
    std::size_t offset = 0;
    for (std::size_t i = 0; i < s.artifacts.size(); ++i) {
        const StoneTool tool = posedArtifact(s, i);
        for (std::size_t f = 0; f < tool.mesh.triangles.size(); ++f) {
            ASSERT_EQ(board.faceArtifact[offset + f], static_cast<int>(i));
            ASSERT_EQ(board.mesh.faceLabels[offset + f], tool.mesh.faceLabels[f]);
        }
        offset += tool.mesh.triangles.size();
    }
    EXPECT_EQ(offset, board.mesh.triangles.size());
    const test::Topology t = test::checkTopology(board.mesh);
    EXPECT_EQ(t.boundaryEdges, 0u);
    EXPECT_EQ(t.nonManifoldEdges, 0u);
    EXPECT_EQ(test::eulerCharacteristic(board.mesh, t), 2 * 6);  // six spheres
    EXPECT_THROW(posedArtifact(s, 6), InvalidArgument);
}
