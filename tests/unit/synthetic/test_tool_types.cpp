#include <string>

#include <gtest/gtest.h>

#include "synthetic/tool_types.h"

using namespace lithoscan::synth;

TEST(SyntheticToolTypes, NamesRoundTrip) {
    EXPECT_EQ(allToolTypes().size(), 6u);
    for (ToolType t : allToolTypes()) {
        const auto parsed = parseToolType(toolTypeName(t));
        ASSERT_TRUE(parsed.has_value()) << toolTypeName(t);
        EXPECT_EQ(*parsed, t);
    }
    EXPECT_STREQ(toolTypeName(ToolType::PotFragment), "pot-fragment");
}

TEST(SyntheticToolTypes, ParsingIsCaseInsensitiveWithAliases) {
    EXPECT_EQ(parseToolType("HandAxe"), ToolType::Handaxe);
    EXPECT_EQ(parseToolType("blade"), ToolType::Knife);
    EXPECT_EQ(parseToolType("pot"), ToolType::PotFragment);
    EXPECT_FALSE(parseToolType("spear").has_value());
    EXPECT_FALSE(parseToolType("").has_value());
    EXPECT_NE(toolTypeList().find("scraper"), std::string::npos);
}

TEST(SyntheticToolTypes, TraitsAreWithinTheGlobalRanges) {
    for (ToolType t : allToolTypes()) {
        const ToolTypeTraits& tr = toolTypeTraits(t);
        EXPECT_GE(tr.minLength, kMinToolLength);
        EXPECT_LE(tr.maxLength, kMaxToolLength);
        EXPECT_LT(tr.minLength, tr.maxLength);
        EXPECT_LE(tr.minEdgeAngle, tr.maxEdgeAngle);
        if (tr.hasSharpEdges) {
            EXPECT_GE(tr.minEdgeAngle, 25.0);
            EXPECT_LE(tr.maxEdgeAngle, 90.0);
        }
    }
    EXPECT_FALSE(toolTypeTraits(ToolType::PotFragment).hasSharpEdges);
    EXPECT_TRUE(toolTypeTraits(ToolType::Arrowhead).bifacial);
}
