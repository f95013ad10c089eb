// The kinds of tool: edge angles in each kind's range, where the scars are, cortex and rims.
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "mesh_checks.h"
#include "synthetic/stone_tool.h"
#include "synthetic/tool_designs.h"

using namespace lithoscan;
using namespace lithoscan::synth;

namespace {

StoneTool make(ToolType t, std::uint64_t seed, double edge = 1.0, double length = 0.0) {
    ToolOptions o;
    o.type = t;
    o.seed = seed;
    o.targetEdge = edge;
    o.length = length;
    return makeStoneTool(o);
}

// Area of the faces of each side (by their scars' side, 0 for blank/cortex) per label.
std::map<std::int32_t, double> areaByLabel(const StoneTool& tool) {
    std::map<std::int32_t, double> area;
    for (std::size_t f = 0; f < tool.mesh.triangles.size(); ++f) area[tool.mesh.faceLabels[f]] += test::faceArea(tool.mesh, f);
    return area;
}

}  // namespace

TEST(SyntheticToolDesigns, WorkingEdgeAnglesAreInTheTypesRange) {
    for (ToolType t : allToolTypes()) {
        const ToolTypeTraits& traits = toolTypeTraits(t);
        if (!traits.hasSharpEdges) continue;
        for (std::uint64_t seed = 1; seed <= 25; ++seed) {
            // Also at the smallest size, where the board puts tools when it is crowded.
            const StoneTool tool = make(t, seed, 1.0, seed % 5 == 0 ? kMinToolLength : 0.0);
            std::size_t working = 0;
            for (const EdgeAngleSample& s : tool.margin) {
                if (!s.workingEdge) continue;
                ++working;
                EXPECT_TRUE(s.sharp);
                EXPECT_GE(s.angleDeg, traits.minEdgeAngle) << toolTypeName(t) << " seed " << seed;
                EXPECT_LE(s.angleDeg, traits.maxEdgeAngle) << toolTypeName(t) << " seed " << seed;
            }
            EXPECT_GT(working, tool.margin.size() / 6) << toolTypeName(t) << " seed " << seed;
            const auto [lo, hi] = workingEdgeAngleRange(tool);
            EXPECT_LE(lo, hi);
            EXPECT_GT(hi - lo, 0.5);  // scars vary the angle along the margin
        }
    }
}

TEST(SyntheticToolDesigns, GroundTruthAngleMatchesTheMeshNearTheMargin) {
    // The dihedral angle of the mesh's two faces on each margin edge, against the analytic
    // truth at its ends: the profile is straight near the margin, so they agree closely.
    for (ToolType t : {ToolType::Arrowhead, ToolType::Handaxe, ToolType::Knife}) {
        const StoneTool tool = make(t, 4, 0.3, 60.0);
        const IndexedMesh& m = tool.mesh;
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> faceOf;
        for (std::size_t f = 0; f < m.triangles.size(); ++f) {
            for (int k = 0; k < 3; ++k) faceOf[{m.triangles[f][k], m.triangles[f][(k + 1) % 3]}] = f;
        }
        std::vector<double> errors;
        const std::size_t n = tool.margin.size();
        for (std::size_t j = 0; j < n; ++j) {
            const std::uint32_t a = tool.margin[j].vertex, b = tool.margin[(j + 1) % n].vertex;
            ASSERT_TRUE(faceOf.count({a, b}) && faceOf.count({b, a}));
            const Eigen::Vector3d n1 = test::faceNormal(m, faceOf[{a, b}]).normalized();
            const Eigen::Vector3d n2 = test::faceNormal(m, faceOf[{b, a}]).normalized();
            const double meshAngle = 180.0 - std::acos(std::clamp(n1.dot(n2), -1.0, 1.0)) * 180.0 / M_PI;
            const double truth = 0.5 * (tool.margin[j].angleDeg + tool.margin[(j + 1) % n].angleDeg);
            errors.push_back(std::abs(meshAngle - truth));
        }
        std::sort(errors.begin(), errors.end());
        EXPECT_LT(errors[errors.size() / 2], 1.5) << toolTypeName(t);    // median
        EXPECT_LT(errors[errors.size() * 9 / 10], 4.0) << toolTypeName(t);
    }
}

TEST(SyntheticToolDesigns, ArrowheadsAndHandaxesAreBifacial) {
    for (ToolType t : {ToolType::Arrowhead, ToolType::Handaxe}) {
        for (std::uint64_t seed = 1; seed <= 5; ++seed) {
            const StoneTool tool = make(t, seed);
            int top = 0, bottom = 0;
            for (const ScarInfo& s : tool.scars) (s.side == FaceSide::Top ? top : bottom)++;
            EXPECT_GE(top, 3);
            EXPECT_GE(bottom, 3);
            // And the faces say so: labelled faces above and below the margin plane.
            bool above = false, below = false;
            for (std::size_t f = 0; f < tool.mesh.triangles.size(); ++f) {
                if (tool.mesh.faceLabels[f] <= 0) continue;
                const ScarInfo& s = tool.scars[static_cast<std::size_t>(tool.mesh.faceLabels[f] - 1)];
                const double z = test::faceCentroid(tool.mesh, f).z();
                (s.side == FaceSide::Top ? above : below) = true;
                EXPECT_EQ(z > 0, s.side == FaceSide::Top);
            }
            EXPECT_TRUE(above && below);
        }
    }
}

TEST(SyntheticToolDesigns, UnifacialToolsHaveAPlainVentralFace) {
    for (ToolType t : {ToolType::Knife, ToolType::Scraper}) {
        for (std::uint64_t seed = 1; seed <= 5; ++seed) {
            const StoneTool tool = make(t, seed);
            EXPECT_GE(tool.scarCount(), 2);
            for (const ScarInfo& s : tool.scars) EXPECT_EQ(s.side, FaceSide::Top) << toolTypeName(t);
            // Scars cover most of the dorsal face (blade removals, retouch).
            const auto area = areaByLabel(tool);
            double scarred = 0.0;
            for (const auto& [label, a] : area) scarred += label > 0 ? a : 0.0;
            EXPECT_GT(scarred, 0.25 * (scarred + area.at(0)));
        }
    }
}

TEST(SyntheticToolDesigns, ScraperFrontIsSteepAndItsSidesAreNot) {
    const StoneTool tool = make(ToolType::Scraper, 3, 0.5);
    double sides = 180.0;
    for (const EdgeAngleSample& s : tool.margin) {
        if (s.position.x() < 0.0f) sides = std::min(sides, static_cast<double>(s.angleDeg));
    }
    EXPECT_LT(sides, 55.0);
    EXPECT_GE(workingEdgeAngleRange(tool).first, 60.0);
    for (const EdgeAngleSample& s : tool.margin) {
        if (s.workingEdge) {
            EXPECT_GT(s.position.x(), 0.0f);  // the distal end
        }
    }
}

TEST(SyntheticToolDesigns, ChoppersAreMostlyCortexWithOneWorkedEnd) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const StoneTool tool = make(ToolType::Chopper, seed);
        const auto area = areaByLabel(tool);
        double total = 0.0;
        for (const auto& [label, a] : area) total += a;
        EXPECT_GT(area.at(0), 0.5 * total) << seed;  // cortex
        EXPECT_GE(tool.scarCount(), 2);
        std::size_t rounded = 0;
        for (const EdgeAngleSample& s : tool.margin) {
            if (!s.sharp) {
                ++rounded;
                EXPECT_FLOAT_EQ(s.angleDeg, 180.0f);
                EXPECT_FALSE(s.workingEdge);
            }
            if (s.workingEdge) {
                EXPECT_GT(s.position.x(), 0.0f);
            }
        }
        EXPECT_GT(rounded, tool.margin.size() / 3);
        for (const ScarInfo& s : tool.scars) EXPECT_GT(s.origin.x(), 0.0f);  // all on the worked end
    }
}

TEST(SyntheticToolDesigns, PotFragmentsAreCurvedRoundedAndUnscarred) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const StoneTool tool = make(ToolType::PotFragment, seed);
        EXPECT_EQ(tool.scarCount(), 0);
        for (std::int32_t l : tool.mesh.faceLabels) ASSERT_EQ(l, kLabelNone);
        for (const EdgeAngleSample& s : tool.margin) {
            EXPECT_FALSE(s.sharp);
            EXPECT_FALSE(s.workingEdge);
            EXPECT_FLOAT_EQ(s.angleDeg, 180.0f);
        }
        // The wall is curved: the margin does not lie in one plane.
        float lo = 1e9f, hi = -1e9f;
        for (const EdgeAngleSample& s : tool.margin) {
            lo = std::min(lo, s.position.z());
            hi = std::max(hi, s.position.z());
        }
        EXPECT_GT(hi - lo, 0.5f) << seed;
        // Wall thickness 6-10 mm (less for very narrow sherds): the thickness across the
        // plate exceeds it only by the curvature's sagitta.
        EXPECT_GT(tool.thickness, 5.0);
    }
}

TEST(SyntheticToolDesigns, DesignDrawsTheSameForTheSameSeed) {
    const HeightfieldDesign a = designTool(ToolType::Handaxe, 9, 80.0);
    const HeightfieldDesign b = designTool(ToolType::Handaxe, 9, 80.0);
    ASSERT_EQ(a.scars.size(), b.scars.size());
    for (std::size_t k = 0; k < a.scars.size(); ++k) EXPECT_EQ(a.scars[k].centre, b.scars[k].centre);
    EXPECT_EQ(a.outline, b.outline);
}
