// The pipeline's per-artifact files and catalogue rows (artifact_output.h).
#include "pipeline/artifact_output.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>

#include <sys/stat.h>

#include "base/error.h"
#include "catalogue/catalogue_transfer.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"

namespace lithoscan::pipeline {

namespace {

using nlohmann::json;

std::string stem(int group) {
    char b[32];
    std::snprintf(b, sizeof b, "artifact-%03d", group);
    return b;
}

json box(const Aabb& b) {
    return {{"min", {b.min.x(), b.min.y(), b.min.z()}}, {"max", {b.max.x(), b.max.y(), b.max.z()}}};
}

void writeJson(const std::filesystem::path& p, const json& j) {
    io::AtomicFileWriter f(p);
    f.write(j.dump(2) + "\n");
    f.commit();
}

}  // namespace

json stageSecondsJson(const proc::StageSeconds& s) {
    return {{"select", s.select},       {"merge", s.merge},           {"registration", s.registration},
            {"reconstruct", s.reconstruct}, {"fill_holes", s.fillHoles}, {"write", s.sink}, {"total", s.total()}};
}

json artifactJson(const proc::ArtifactRecord& r) {
    json heads = json::object();
    for (int h = 0; h < kHeadCount; ++h)
        heads[std::string(1, headLetter(headFromIndex(h)))] = {{"before", r.merge.before[static_cast<std::size_t>(h)]},
                                                                {"after", r.merge.after[static_cast<std::size_t>(h)]}};
    json m = json::array();
    const Eigen::Matrix4d T = r.frame.boardFromArtifact();
    for (int i = 0; i < 4; ++i) m.push_back({T(i, 0), T(i, 1), T(i, 2), T(i, 3)});
    json j = {{"format", "lithoscan-artifact"},
              {"version", 1},
              {"group", r.group},
              {"ok", r.ok},
              {"board_position_mm", {r.boardCentroid.x(), r.boardCentroid.y(), r.boardCentroid.z()}},
              {"board_bounds_mm", box(r.boardBounds)},
              {"board_from_artifact", m},
              {"extent_mm", {r.frame.extent.x(), r.frame.extent.y(), r.frame.extent.z()}},
              {"flags", r.flags},
              {"points", {{"before_merging", r.merge.pointsBefore},
                          {"after_merging", r.merge.pointsAfter},
                          {"key_head", std::string(1, headLetter(r.merge.keyHead))},
                          {"key_spacing_mm", r.merge.keySpacing},
                          {"per_head", heads}}},
              {"triangles", r.triangles},
              {"layers", r.layersUsed},
              {"holes", {{"found", r.holesFound}, {"filled", r.holesFilled}}},
              {"seconds", stageSecondsJson(r.seconds)}};
    if (!r.ok) j["error"] = r.error;
    return j;
}

json groupingJson(const proc::GroupingResult& g) {
    json groups = json::array();
    for (const auto& gr : g.groups) {
        json close = json::array();
        for (const auto& c : gr.close) close.push_back({{"group", c.group}, {"gap_mm", c.gap}});
        groups.push_back({{"group", gr.id},
                          {"points", gr.points.size()},
                          {"board_position_mm", {gr.centroid.x(), gr.centroid.y(), gr.centroid.z()}},
                          {"board_bounds_mm", box(gr.bounds)},
                          {"close", close},
                          {"touching", (gr.flags & proc::kGroupTouching) != 0},
                          {"possibly_split", (gr.flags & proc::kGroupSplit) != 0},
                          {"solidity", gr.solidity},
                          {"flags", gr.describeFlags()}});
    }
    return {{"points", g.inputPoints},        {"glass_points", g.glassPoints}, {"below_glass_points", g.belowGlassPoints},
            {"stray_points", g.strayPoints},  {"stray_clusters", g.strayClusters}, {"seconds", g.seconds},
            {"groups", groups}};
}

void writeArtifact(const std::filesystem::path& out, proc::ArtifactOutput& a) {
    const std::string s = stem(a.record.group);
    const auto t = std::chrono::steady_clock::now();
    if (a.record.ok) {
        writePointCloud(out / (s + ".ply"), a.merged);
        writeMesh(out / (s + "-mesh.ply"), a.mesh);
    }
    a.record.seconds.sink = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    writeJson(out / (s + ".json"), artifactJson(a.record));
}

void storeInCatalogue(const CatalogueTarget& t, const proc::ArtifactOutput& a) {
    const proc::ArtifactRecord& r = a.record;
    const json record = artifactJson(r);
    cat::ProcessedArtifact p;
    std::string pattern = t.inventoryPattern;
    if (const auto at = pattern.find("{session}"); at != std::string::npos)
        pattern.replace(at, 9, std::filesystem::absolute(t.session).lexically_normal().filename().string());
    const auto typed = t.inventories.find(r.group);
    p.meta.inventory = typed != t.inventories.end() ? typed->second : cat::formatInventory(pattern, r.group);
    p.meta.collection = t.collection;
    p.mesh = &a.mesh;
    p.cloud = &a.merged;
    cat::Provenance& prov = p.provenance;
    prov.sessionFolder = std::filesystem::absolute(t.session).lexically_normal().string();
    // The scan's time: when the session's plan was written (session.json).
    struct stat st {};
    if (::stat((t.session / "session.json").c_str(), &st) == 0) {
        char buf[32];
        std::tm tm{};
        std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", ::gmtime_r(&st.st_mtime, &tm));
        prov.sessionDate = buf;
    }
    prov.device = t.device;
    prov.firmware = t.firmware;
    prov.calibrationJson = t.calibrationJson;
    prov.placementJson = json{{"group", r.group},
                              {"board_position_mm", record["board_position_mm"]},
                              {"board_bounds_mm", record["board_bounds_mm"]},
                              {"board_from_artifact", record["board_from_artifact"]},
                              {"flags", r.flags}}.dump();
    const auto& ro = t.pipeline.reconstruction;
    prov.stages = {
        {"grouping", json{{"link_distance_mm", t.grouping.linkDistance}, {"min_points", t.grouping.minPoints}}.dump(),
         json{{"group", r.group}, {"flags", r.flags}}.dump(), ""},
        {"registration", "{}", json{{"board_from_artifact", record["board_from_artifact"]}, {"extent_mm", record["extent_mm"]}}.dump(), ""},
        {"merging", "{}", record["points"].dump(), ""},
        {"reconstruction", json{{"k", ro.k}, {"mu", ro.mu}}.dump(), json{{"triangles", r.triangles}, {"layers", r.layersUsed}}.dump(), ""},
        {"hole_filling", json{{"enabled", t.pipeline.fillHoles}}.dump(), record["holes"].dump(), ""},
        {"timing", "{}", record["seconds"].dump(), ""},
    };
    cat::Catalogue catalogue = cat::Catalogue::open(t.location);
    cat::storeProcessedArtifact(catalogue, p);
}

}  // namespace lithoscan::pipeline
