// lithoscan-cli as a user meets it: exit codes, help, and the commands' effects on files.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "e2e/run_command.h"
#include "io/mesh_io.h"
#include "e2e/cli_fixtures.h"
#include "test_support.h"

using namespace lithoscan;
using lithoscan::test::cli;
using lithoscan::test::openCube;
using lithoscan::test::runCommand;

TEST(Cli, NoCommandIsAUsageError) {
    test::ScratchDir dir;
    const auto r = cli("", dir);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("lithoscan-cli"), std::string::npos);
}

TEST(Cli, UnknownOptionIsAUsageError) {
    test::ScratchDir dir;
    writeMesh(dir / "cube.ply", openCube());
    const auto r = cli("stats --frobnicate '" + (dir / "cube.ply").string() + "'", dir);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("frobnicate"), std::string::npos);
}

TEST(Cli, VersionAndHelp) {
    test::ScratchDir dir;
    auto r = cli("--version", dir);
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_NE(r.out.find("lithoscan-cli 0."), std::string::npos);
    r = cli("--help", dir);
    EXPECT_EQ(r.exitCode, 0);
    for (const char* name : {"convert", "stats", "synth", "synth-board", "reconstruct", "fill-holes", "demo"})
        EXPECT_NE(r.out.find(name), std::string::npos) << name;
}

TEST(Cli, HelpForEveryCommand) {
    test::ScratchDir dir;
    for (const std::string name : {"convert", "stats", "synth", "synth-board", "reconstruct", "fill-holes", "demo"}) {
        auto r = cli("help " + name, dir);
        EXPECT_EQ(r.exitCode, 0) << name;
        EXPECT_NE(r.out.find(name), std::string::npos) << name;
        r = cli(name + " --help", dir);
        EXPECT_EQ(r.exitCode, 0) << name;
        EXPECT_NE(r.out.find("Usage"), std::string::npos) << name;
    }
    const auto r = cli("help nosuchcommand", dir);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("nosuchcommand"), std::string::npos);
}

TEST(Cli, StatsCountsAnOpenMesh) {
    test::ScratchDir dir;
    writeMesh(dir / "cube.ply", openCube());
    const auto r = cli("stats --json '" + (dir / "cube.ply").string() + "'", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["vertices"], 8);
    EXPECT_EQ(j["faces"], 10);
    EXPECT_EQ(j["edges"], 17);  // 12 cube edges + 5 diagonals
    EXPECT_EQ(j["boundary_edges"], 4);
    EXPECT_EQ(j["boundary_loops"], 1);
    EXPECT_EQ(j["non_manifold_edges"], 0);
    EXPECT_EQ(j["inconsistent_edges"], 0);
    EXPECT_EQ(j["closed"], false);
    EXPECT_TRUE(j["volume_mm3"].is_null());
    EXPECT_NEAR(j["area_mm2"].get<double>(), 5.0, 1e-6);
}

TEST(Cli, StatsTableIsReadable) {
    test::ScratchDir dir;
    writeMesh(dir / "cube.obj", openCube());
    const auto r = cli("stats '" + (dir / "cube.obj").string() + "'", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("boundary loops        1"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("not closed"), std::string::npos);
}

TEST(Cli, ConvertKeepsFacesAndLabels) {
    test::ScratchDir dir;
    writeMesh(dir / "cube.ply", openCube());
    const auto r = cli("convert '" + (dir / "cube.ply").string() + "' '" + (dir / "cube.off").string() + "'", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("10 faces"), std::string::npos);
    const IndexedMesh back = readMesh(dir / "cube.off");
    EXPECT_EQ(back.triangles.size(), 10u);
    const auto r2 = cli("convert --ascii '" + (dir / "cube.ply").string() + "' '" + (dir / "copy.ply").string() + "'", dir);
    ASSERT_EQ(r2.exitCode, 0) << r2.err;
    EXPECT_EQ(readMesh(dir / "copy.ply").faceLabels, openCube().faceLabels);
}

TEST(Cli, ConvertMeshToPointsWritesVertices) {
    test::ScratchDir dir;
    writeMesh(dir / "cube.stl", openCube());
    const auto r = cli("convert '" + (dir / "cube.stl").string() + "' '" + (dir / "cube.xyz").string() + "'", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(readPointCloud(dir / "cube.xyz").size(), 8u);
}

TEST(Cli, DamagedInputIsARuntimeErrorThatNamesTheFile) {
    test::ScratchDir dir;
    {
        std::ofstream f(dir / "bad.ply");
        f << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
             "0 0 0\n1 1\n";
    }
    const auto r = cli("stats '" + (dir / "bad.ply").string() + "'", dir);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("bad.ply"), std::string::npos) << r.err;
}

TEST(Cli, MissingInputAndUnknownFormat) {
    test::ScratchDir dir;
    auto r = cli("stats '" + (dir / "nothere.ply").string() + "'", dir);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("nothere.ply"), std::string::npos);
    writeMesh(dir / "cube.ply", openCube());
    r = cli("convert '" + (dir / "cube.ply").string() + "' '" + (dir / "cube.docx").string() + "'", dir);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("cube.docx"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "cube.docx"));
}

TEST(Cli, SynthThenReconstructGivesAClosedMesh) {
    test::ScratchDir dir;
    const std::string pts = (dir / "pts.ply").string(), mesh = (dir / "mesh.ply").string();
    auto r = cli("synth --type pot-fragment --seed 2 --length 30 --mesh '" + (dir / "truth.ply").string() +
                     "' --points '" + pts + "' --spacing 0.3 --noise 0.01",
                 dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = cli("reconstruct '" + pts + "' -o '" + mesh + "' --json", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["triangles"].get<int>(), 1000);
    EXPECT_EQ(j["layers"]["used"], false);  // a sherd has no sharp margin
    EXPECT_EQ(j["topology"]["boundary_loops"], 0);
    EXPECT_EQ(j["topology"]["non_manifold_edges"], 0);
    EXPECT_GT(j["seconds"]["total"].get<double>(), 0.0);
    EXPECT_EQ(readMesh(mesh).triangles.size(), j["triangles"].get<std::size_t>());
    // Forced layers and a thread limit are honoured.
    r = cli("reconstruct '" + pts + "' -o '" + mesh + "' --layers on --threads 1 --json", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["layers"]["used"], true);
}

TEST(Cli, ReconstructRefusesBadOptionsAndTooFewPoints) {
    test::ScratchDir dir;
    {
        std::ofstream f(dir / "two.xyz");
        f << "0 0 0\n1 0 0\n";
    }
    const std::string in = (dir / "two.xyz").string(), out = (dir / "m.ply").string();
    auto r = cli("reconstruct '" + in + "' -o '" + out + "' --layers maybe", dir);
    EXPECT_EQ(r.exitCode, 2);
    r = cli("reconstruct '" + in + "' -o '" + out + "'", dir);
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("at least 3 points"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, DemoCalibratesScansAndProcessesABoard) {
    test::ScratchDir dir;
    const auto out = dir / "demo";
    const auto r = cli("demo --artifacts 2 --seed 3 --out '" + out.string() + "'", dir);
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    // The heads were calibrated on the simulator's spheres, and the board was processed with it.
    EXPECT_TRUE(std::filesystem::exists(out / "calibration-session" / "calibration.json"));
    EXPECT_TRUE(std::filesystem::exists(out / "board-session" / "calibration.json"));
    EXPECT_TRUE(std::filesystem::exists(out / "scene.json"));
    std::ifstream f(out / "artifacts" / "summary.json");
    const auto summary = nlohmann::json::parse(f);
    EXPECT_EQ(summary["calibration"], "calibration.json");
    EXPECT_EQ(summary["artifacts"].get<int>(), 2);
    EXPECT_EQ(summary["failed"].get<int>(), 0);
    for (const char* name : {"artifact-000-mesh.ply", "artifact-001-mesh.ply"})
        EXPECT_GT(readMesh(out / "artifacts" / name).triangles.size(), 500u) << name;
    EXPECT_NE(r.out.find("2 artifacts found (2 laid on the board)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("p95 err"), std::string::npos) << r.out;
}
