#include "synthetic/scene_json.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/error.h"

namespace lithoscan::synth {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "lithoscan-board-scene";
constexpr int kVersion = 1;

// Reads fields and names the one at fault: "artifacts[3].pose.rotation: expected ...".
class FieldReader {
public:
    explicit FieldReader(std::filesystem::path source) : source_(std::move(source)) {}

    [[noreturn]] void fail(const std::string& where, const std::string& what) const {
        throw IoError(source_, where + ": " + what);
    }
    const json& field(const json& object, const char* key, const std::string& where) const {
        if (!object.is_object()) fail(where, "expected an object");
        const auto it = object.find(key);
        if (it == object.end()) fail(join(where, key), "missing");
        return *it;
    }
    double number(const json& object, const char* key, const std::string& where) const {
        const json& v = field(object, key, where);
        if (!v.is_number()) fail(join(where, key), "expected a number");
        return v.get<double>();
    }
    std::uint64_t unsignedNumber(const json& object, const char* key, const std::string& where) const {
        const json& v = field(object, key, where);
        if (!v.is_number_unsigned()) fail(join(where, key), "expected a non-negative integer");
        return v.get<std::uint64_t>();
    }
    std::string text(const json& object, const char* key, const std::string& where) const {
        const json& v = field(object, key, where);
        if (!v.is_string()) fail(join(where, key), "expected a string");
        return v.get<std::string>();
    }
    const json& array(const json& object, const char* key, const std::string& where, std::size_t size = 0) const {
        const json& v = field(object, key, where);
        if (!v.is_array()) fail(join(where, key), "expected an array");
        if (size && v.size() != size) fail(join(where, key), "expected " + std::to_string(size) + " elements");
        return v;
    }
    double element(const json& array, std::size_t i, const std::string& where) const {
        if (!array.is_array() || i >= array.size() || !array[i].is_number()) {
            fail(where + "[" + std::to_string(i) + "]", "expected a number");
        }
        return array[i].get<double>();
    }
    static std::string join(const std::string& where, const char* key) {
        return where.empty() ? std::string(key) : where + "." + key;
    }

private:
    std::filesystem::path source_;
};

}  // namespace

std::string sceneToJson(const BoardScene& scene) {
    json root;
    root["format"] = kFormat;
    root["version"] = kVersion;
    root["board"] = {{"width", scene.boardWidth}, {"depth", scene.boardDepth}};
    root["seed"] = scene.seed;
    root["minGap"] = scene.minGap;
    root["border"] = scene.border;
    root["closeGap"] = scene.closeGap;
    json artifacts = json::array();
    for (const SceneArtifact& a : scene.artifacts) {
        json rotation = json::array();
        for (int r = 0; r < 3; ++r) {
            rotation.push_back({a.pose.rotation(r, 0), a.pose.rotation(r, 1), a.pose.rotation(r, 2)});
        }
        json footprint = json::array();
        for (const auto& p : a.footprint) footprint.push_back({p.x(), p.y()});
        artifacts.push_back({
            {"id", a.id},
            {"type", toolTypeName(a.tool.type)},
            {"seed", a.tool.seed},
            {"length", a.tool.length},
            {"targetEdge", a.tool.targetEdge},
            {"maxFaces", a.tool.maxFaces},
            {"width", a.width},
            {"thickness", a.thickness},
            {"pose",
             {{"rotation", rotation},
              {"translation", {a.pose.translation.x(), a.pose.translation.y(), a.pose.translation.z()}}}},
            {"footprint", footprint},
        });
    }
    root["artifacts"] = std::move(artifacts);
    json pairs = json::array();
    for (const ClosePair& p : scene.closePairs) pairs.push_back({{"a", p.a}, {"b", p.b}, {"gap", p.gap}});
    root["closePairs"] = std::move(pairs);
    return root.dump(1) + "\n";
}

BoardScene sceneFromJson(std::string_view text, const std::filesystem::path& source) {
    json root;
    try {
        root = json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
        throw IoError(source, FileLocation::atByte(e.byte), std::string("not valid JSON: ") + e.what());
    }
    const FieldReader r(source);
    if (r.text(root, "format", "") != kFormat) r.fail("format", std::string("expected \"") + kFormat + "\"");
    const json& version = r.field(root, "version", "");
    if (!version.is_number_integer() || version.get<int>() != kVersion) {
        r.fail("version", "unsupported (this program reads version " + std::to_string(kVersion) + ")");
    }
    BoardScene scene;
    const json& board = r.field(root, "board", "");
    scene.boardWidth = r.number(board, "width", "board");
    scene.boardDepth = r.number(board, "depth", "board");
    scene.seed = r.unsignedNumber(root, "seed", "");
    scene.minGap = r.number(root, "minGap", "");
    scene.border = r.number(root, "border", "");
    scene.closeGap = r.number(root, "closeGap", "");
    const json& artifacts = r.array(root, "artifacts", "");
    for (std::size_t i = 0; i < artifacts.size(); ++i) {
        const std::string where = "artifacts[" + std::to_string(i) + "]";
        const json& a = artifacts[i];
        SceneArtifact art;
        const json& id = r.field(a, "id", where);
        if (!id.is_number_integer() || id.get<long long>() != static_cast<long long>(i)) {
            r.fail(where + ".id", "expected " + std::to_string(i) + " (ids are the artifacts' positions)");
        }
        art.id = static_cast<int>(i);
        const std::string type = r.text(a, "type", where);
        const auto parsed = parseToolType(type);
        if (!parsed) r.fail(where + ".type", "unknown type \"" + type + "\" (known: " + toolTypeList() + ")");
        art.tool.type = *parsed;
        art.tool.seed = r.unsignedNumber(a, "seed", where);
        art.tool.length = r.number(a, "length", where);
        art.tool.targetEdge = r.number(a, "targetEdge", where);
        art.tool.maxFaces = static_cast<std::size_t>(r.unsignedNumber(a, "maxFaces", where));
        art.width = r.number(a, "width", where);
        art.thickness = r.number(a, "thickness", where);
        const json& pose = r.field(a, "pose", where);
        const json& rotation = r.array(pose, "rotation", where + ".pose", 3);
        for (std::size_t row = 0; row < 3; ++row) {
            const std::string rw = where + ".pose.rotation[" + std::to_string(row) + "]";
            if (!rotation[row].is_array() || rotation[row].size() != 3) r.fail(rw, "expected 3 numbers");
            for (std::size_t c = 0; c < 3; ++c) {
                art.pose.rotation(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(c)) = r.element(rotation[row], c, rw);
            }
        }
        const json& translation = r.array(pose, "translation", where + ".pose", 3);
        for (std::size_t c = 0; c < 3; ++c) {
            art.pose.translation(static_cast<Eigen::Index>(c)) = r.element(translation, c, where + ".pose.translation");
        }
        const json& footprint = r.array(a, "footprint", where);
        for (std::size_t k = 0; k < footprint.size(); ++k) {
            const std::string fw = where + ".footprint[" + std::to_string(k) + "]";
            if (!footprint[k].is_array() || footprint[k].size() != 2) r.fail(fw, "expected 2 numbers");
            art.footprint.emplace_back(r.element(footprint[k], 0, fw), r.element(footprint[k], 1, fw));
        }
        scene.artifacts.push_back(std::move(art));
    }
    const json& pairs = r.array(root, "closePairs", "");
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const std::string where = "closePairs[" + std::to_string(i) + "]";
        ClosePair p;
        const double a = r.number(pairs[i], "a", where), b = r.number(pairs[i], "b", where);
        p.a = static_cast<int>(a);
        p.b = static_cast<int>(b);
        if (p.a != a || p.b != b || p.a < 0 || p.b < 0 || static_cast<std::size_t>(p.a) >= scene.artifacts.size() ||
            static_cast<std::size_t>(p.b) >= scene.artifacts.size() || p.a == p.b) {
            r.fail(where, "a and b must be two different artifact ids");
        }
        p.gap = r.number(pairs[i], "gap", where);
        scene.closePairs.push_back(p);
    }
    return scene;
}

void writeBoardScene(const std::filesystem::path& path, const BoardScene& scene) {
    const std::string text = sceneToJson(scene);
    std::filesystem::path temporary = path;
    temporary += ".part";
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) throw IoError(path, "cannot open for writing");
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        if (!out) {
            std::error_code ec;
            std::filesystem::remove(temporary, ec);
            throw IoError(path, "write failed");
        }
    }
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (ec) {
        std::filesystem::remove(temporary, ec);
        throw IoError(path, "cannot replace the file: " + ec.message());
    }
}

BoardScene readBoardScene(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path, "cannot open for reading");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return sceneFromJson(buffer.str(), path);
}

}  // namespace lithoscan::synth
