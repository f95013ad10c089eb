// lithoscan-cli catalogue ... as a curator runs it (issue 14): a catalogue made, filled, edited,
// searched, imported into from files made elsewhere and exported from, with every face's label
// kept exactly, on SQLite and on PostgreSQL; bad input refused with a clear message.
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "e2e/run_command.h"
#include "io/mesh_io.h"
#include "support/test_databases.h"
#include "synthetic/stone_tool.h"
#include "test_support.h"

namespace lithoscan::test {
namespace {

using nlohmann::json;

CommandResult cli(const std::string& args, const ScratchDir& dir) { return runCommand(LITHOSCAN_CLI, args, dir.path()); }

// A labelled tool plus faces that share no vertex, with arbitrary labels (the round trip's hard cases).
IndexedMesh labelledMesh() {
    synth::ToolOptions o;
    o.type = synth::ToolType::Scraper;
    o.seed = 11;
    o.targetEdge = 1.5;
    IndexedMesh m = std::move(synth::makeStoneTool(o).mesh);
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::int32_t> label(-1000000, 1000000);
    for (int i = 0; i < 200; ++i) {
        const auto base = static_cast<std::uint32_t>(m.vertices.size());
        const float x = 100.0f + 3.0f * float(i);
        m.vertices.addPoint({x, 0, 0});
        m.vertices.addPoint({x + 1, 0, 0});
        m.vertices.addPoint({x, 1, 0});
        m.triangles.push_back({base, base + 1, base + 2});
        m.faceLabels.push_back(i == 0 ? INT32_MIN : i == 1 ? INT32_MAX : label(rng));
    }
    if (m.vertices.hasNormals()) m.vertices.dropNormals();
    return m;
}

class CatalogueCli : public ::testing::TestWithParam<bool> {
protected:
    std::string location() {
        if (!GetParam()) return (dir / "lab.lithocat").string();
        if (!pg) pg.emplace();
        return pg->url();
    }
    std::string cat() { return "'" + location() + "'"; }
    ScratchDir dir;
    std::optional<FreshPostgresDatabase> pg;
};

TEST_P(CatalogueCli, ACuratorsRoundOfCommands) {
    ASSERT_EQ(cli("catalogue create " + cat(), dir).exitCode, 0);
    for (const char* add : {"--inventory 2026-LS-0001 --set site=Abri --set material=flint --set class=scraper --set weight_g=31",
                            "--inventory 2026-LS-0002 --set site=Abri --set material=chert",
                            "--inventory 2026-LS-0003 --set site=Grotte --set material=flint"}) {
        const auto r = cli("catalogue add " + cat() + " " + add, dir);
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    const auto dup = cli("catalogue add " + cat() + " --inventory 2026-LS-0001", dir);
    EXPECT_EQ(dup.exitCode, 1);
    EXPECT_NE(dup.err.find("already"), std::string::npos) << dup.err;

    const auto listed = cli("catalogue list " + cat() + " --filter site=Abri --filter material=flint --json", dir);
    ASSERT_EQ(listed.exitCode, 0) << listed.err;
    const json rows = json::parse(listed.out);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0]["inventory"], "2026-LS-0001");
    EXPECT_EQ(rows[0]["fields"]["weight_g"], "31");

    ASSERT_EQ(cli("catalogue edit " + cat() + " 2026-LS-0002 --set context=US12 --based-on 1", dir).exitCode, 0);
    const auto stale = cli("catalogue edit " + cat() + " 2026-LS-0002 --set context=US13 --based-on 1", dir);
    EXPECT_EQ(stale.exitCode, 1);
    EXPECT_NE(stale.err.find("changed by"), std::string::npos) << stale.err;
    const auto history = cli("catalogue history " + cat() + " 2026-LS-0002 --json", dir);
    ASSERT_EQ(history.exitCode, 0);
    const json h = json::parse(history.out);
    ASSERT_EQ(h.size(), 2u);
    EXPECT_EQ(h[1]["new"], "US12");

    const auto missing = cli("catalogue show " + cat() + " 2026-LS-9999", dir);
    EXPECT_EQ(missing.exitCode, 1);
    EXPECT_NE(missing.err.find("no artifact with inventory number 2026-LS-9999"), std::string::npos) << missing.err;
    EXPECT_EQ(cli("catalogue check " + cat(), dir).exitCode, 0);
    EXPECT_EQ(cli("catalogue help import", dir).exitCode, 0);
}

TEST_P(CatalogueCli, APlyWithLabelsComesBackWithEveryLabelExactly) {
    const IndexedMesh mesh = labelledMesh();
    writeMesh(dir / "scan-labelled.ply", mesh);
    ASSERT_EQ(cli("catalogue create " + cat(), dir).exitCode, 0);
    const auto imported = cli("catalogue import " + cat() + " '" + (dir / "scan-labelled.ply").string() + "' --inventory 2026-LS-0042", dir);
    ASSERT_EQ(imported.exitCode, 0) << imported.err;
    EXPECT_NE(imported.out.find("labels as scars v1"), std::string::npos) << imported.out;

    const auto exported = cli("catalogue export " + cat() + " 2026-LS-0042 -o '" + (dir / "out.ply").string() + "'", dir);
    ASSERT_EQ(exported.exitCode, 0) << exported.err;
    const IndexedMesh back = readMesh(dir / "out.ply");
    ASSERT_EQ(back.triangles.size(), mesh.triangles.size());
    EXPECT_EQ(back.faceLabels, mesh.faceLabels);
    EXPECT_EQ(back.triangles, mesh.triangles);

    // Every other format, a metadata record and the per-label figures.
    for (const char* ext : {".obj", ".stl", ".off", ".glb", ".om", ".json", ".csv"}) {
        const auto path = dir / (std::string("out") + ext);
        const auto r = cli("catalogue export " + cat() + " 2026-LS-0042 -o '" + path.string() + "'", dir);
        EXPECT_EQ(r.exitCode, 0) << ext << ": " << r.err;
        EXPECT_GT(std::filesystem::file_size(path), 100u) << ext;
    }
    EXPECT_TRUE(std::filesystem::exists(dir / "out.mtl"));
    const json record = json::parse(slurp(dir / "out.json"));
    EXPECT_EQ(record["inventory"], "2026-LS-0042");
    EXPECT_EQ(record["annotations"]["scars"]["versions"].size(), 1u);

    // The exported PLY carries the metadata: imported into another catalogue it keeps its number.
    const std::string other = GetParam() ? location() : (dir / "other.lithocat").string();
    if (!GetParam()) {
        ASSERT_EQ(cli("catalogue create '" + other + "'", dir).exitCode, 0);
        const auto again = cli("catalogue import '" + other + "' '" + (dir / "out.ply").string() + "'", dir);
        ASSERT_EQ(again.exitCode, 0) << again.err;
        EXPECT_NE(again.out.find("2026-LS-0042"), std::string::npos) << again.out;
    }
    // A folder export of everything, with its index.
    const auto folder = cli("catalogue export " + cat() + " --all -o '" + (dir / "export").string() + "' --format glb", dir);
    ASSERT_EQ(folder.exitCode, 0) << folder.err;
    EXPECT_TRUE(std::filesystem::exists(dir / "export" / "index.csv"));
    EXPECT_TRUE(std::filesystem::exists(dir / "export" / "2026-LS-0042.glb"));
    EXPECT_EQ(json::parse(slurp(dir / "export" / "index.json"))["count"], 1);
}

TEST_P(CatalogueCli, ARegisterFromASpreadsheetAndAPointCloud) {
    ASSERT_EQ(cli("catalogue create " + cat(), dir).exitCode, 0);
    {
        std::ofstream f(dir / "register.csv");
        f << "\xEF\xBB\xBFInv. No.;Site;Layer;Raw material;Type;Remarks;Weight (g)\r\n"
          << "A-1;Abri;US 3;flint;\"end scraper; fine\";\"said \"\"good\"\"\";12\r\n"
          << "A-2;Abri;US 4;quartzite;flake;;7\r\n";
    }
    const auto r = cli("catalogue import " + cat() + " '" + (dir / "register.csv").string() + "'", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("2 added"), std::string::npos) << r.out;
    const json a1 = json::parse(cli("catalogue show " + cat() + " A-1 --json", dir).out);
    EXPECT_EQ(a1["context"], "US 3");
    EXPECT_EQ(a1["material"], "flint");
    EXPECT_EQ(a1["class"], "end scraper; fine");
    EXPECT_EQ(a1["notes"], "said \"good\"");
    EXPECT_EQ(a1["fields"]["Weight (g)"], "12");

    // A point cloud from another scanner: reconstructed on import, its cloud kept.
    synth::ToolOptions o;
    o.type = synth::ToolType::Arrowhead;
    o.seed = 2;
    IndexedMesh tool = std::move(synth::makeStoneTool(o).mesh);
    writePointCloud(dir / "other-scanner.xyz", tool.vertices);
    const auto c = cli("catalogue import " + cat() + " '" + (dir / "other-scanner.xyz").string() + "' --inventory A-2", dir);
    ASSERT_EQ(c.exitCode, 0) << c.err;
    EXPECT_NE(c.out.find("reconstructed"), std::string::npos) << c.out;
    const json a2 = json::parse(cli("catalogue show " + cat() + " A-2 --json", dir).out);
    EXPECT_GT(a2["mesh"]["faces"].get<int>(), 1000);
    EXPECT_EQ(a2["cloud"]["points"].get<std::size_t>(), tool.vertices.size());
    EXPECT_EQ(a2["material"], "quartzite");  // the register's row stays
}

TEST_P(CatalogueCli, BadInputIsRefusedWithItsCause) {
    {
        std::ofstream f(dir / "notes.lithocat");
        f << "not a catalogue";
    }
    const auto notCat = cli("catalogue list '" + (dir / "notes.lithocat").string() + "'", dir);
    EXPECT_EQ(notCat.exitCode, 1);
    EXPECT_NE(notCat.err.find("not a Lithoscan catalogue"), std::string::npos) << notCat.err;
    ASSERT_EQ(cli("catalogue create " + cat(), dir).exitCode, 0);
    {
        std::ofstream f(dir / "broken.ply");
        f << "ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float x\nend_header\n";
    }
    const auto broken = cli("catalogue import " + cat() + " '" + (dir / "broken.ply").string() + "'", dir);
    EXPECT_EQ(broken.exitCode, 1);
    EXPECT_NE(broken.err.find("broken.ply"), std::string::npos) << broken.err;
    EXPECT_EQ(json::parse(cli("catalogue info " + cat() + " --json", dir).out)["artifacts"], 0);
    const auto badFilter = cli("catalogue list " + cat() + " --filter site", dir);
    EXPECT_EQ(badFilter.exitCode, 2);
}

INSTANTIATE_TEST_SUITE_P(Engines, CatalogueCli, ::testing::Values(false, true),
                         [](const auto& p) { return p.param ? "PostgreSQL" : "SQLite"; });

}  // namespace
}  // namespace lithoscan::test
