#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "synthetic/scene_json.h"
#include "test_support.h"

using namespace lithoscan;
using namespace lithoscan::synth;

namespace {

const BoardScene& scene() {
    static const BoardScene s = [] {
        BoardOptions o;
        o.artifacts = 8;
        o.seed = 21;
        o.closePairs = 2;
        o.targetEdge = 1.2;
        return makeBoardScene(o);
    }();
    return s;
}

std::string errorOf(const std::string& text) {
    try {
        sceneFromJson(text, "bad.json");
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(SyntheticSceneJson, RoundTripIsExact) {
    const BoardScene& s = scene();
    const std::string text = sceneToJson(s);
    const BoardScene back = sceneFromJson(text);
    EXPECT_EQ(sceneToJson(back), text);
    ASSERT_EQ(back.artifacts.size(), s.artifacts.size());
    for (std::size_t i = 0; i < s.artifacts.size(); ++i) {
        const SceneArtifact &a = s.artifacts[i], &b = back.artifacts[i];
        EXPECT_EQ(a.tool.type, b.tool.type);
        EXPECT_EQ(a.tool.seed, b.tool.seed);
        EXPECT_EQ(a.tool.length, b.tool.length);
        EXPECT_EQ(a.pose.rotation, b.pose.rotation);
        EXPECT_EQ(a.pose.translation, b.pose.translation);
        EXPECT_EQ(a.footprint, b.footprint);
    }
    ASSERT_EQ(back.closePairs.size(), 2u);
    EXPECT_EQ(back.closePairs[0].gap, s.closePairs[0].gap);
    // The file is enough to rebuild the posed meshes bit for bit.
    const StoneTool x = posedArtifact(s, 3), y = posedArtifact(back, 3);
    EXPECT_EQ(x.mesh.vertices.xs(), y.mesh.vertices.xs());
    EXPECT_EQ(x.mesh.vertices.zs(), y.mesh.vertices.zs());
    EXPECT_EQ(x.mesh.faceLabels, y.mesh.faceLabels);
}

TEST(SyntheticSceneJson, FileRoundTrip) {
    test::ScratchDir dir;
    const auto path = dir / "scene.json";
    writeBoardScene(path, scene());
    EXPECT_FALSE(std::filesystem::exists(dir / "scene.json.part"));
    EXPECT_EQ(sceneToJson(readBoardScene(path)), sceneToJson(scene()));
    try {
        readBoardScene(dir / "missing.json");
        FAIL();
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos);
    }
}

TEST(SyntheticSceneJson, MalformedJsonNamesTheFileAndOffset) {
    const std::string e = errorOf("{\"format\": \"lithoscan-board-scene\", ");
    EXPECT_NE(e.find("bad.json"), std::string::npos) << e;
    EXPECT_NE(e.find("byte"), std::string::npos) << e;
}

TEST(SyntheticSceneJson, MissingOrWrongFieldsAreNamed) {
    nlohmann::json doc = nlohmann::json::parse(sceneToJson(scene()));
    {
        auto d = doc;
        d["artifacts"][1]["pose"].erase("rotation");
        const std::string e = errorOf(d.dump());
        EXPECT_NE(e.find("artifacts[1].pose.rotation: missing"), std::string::npos) << e;
        EXPECT_NE(e.find("bad.json"), std::string::npos) << e;
    }
    {
        auto d = doc;
        d["artifacts"][2]["type"] = "spearhead";
        EXPECT_NE(errorOf(d.dump()).find("artifacts[2].type"), std::string::npos);
    }
    {
        auto d = doc;
        d["artifacts"][0]["seed"] = "seven";
        EXPECT_NE(errorOf(d.dump()).find("artifacts[0].seed: expected a non-negative integer"), std::string::npos);
    }
    {
        auto d = doc;
        d["artifacts"][0]["pose"]["translation"] = {1.0, 2.0};
        EXPECT_NE(errorOf(d.dump()).find("artifacts[0].pose.translation: expected 3 elements"), std::string::npos);
    }
    {
        auto d = doc;
        d["format"] = "something-else";
        EXPECT_NE(errorOf(d.dump()).find("format"), std::string::npos);
    }
    {
        auto d = doc;
        d.erase("board");
        EXPECT_NE(errorOf(d.dump()).find("board: missing"), std::string::npos);
    }
    {
        auto d = doc;
        d["closePairs"][0]["b"] = 99;
        EXPECT_NE(errorOf(d.dump()).find("closePairs[0]"), std::string::npos);
    }
    {
        auto d = doc;
        d["version"] = 2;
        EXPECT_NE(errorOf(d.dump()).find("version"), std::string::npos);
    }
}
