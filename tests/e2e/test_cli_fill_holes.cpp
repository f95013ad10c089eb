// lithoscan-cli fill-holes and reconstruct --fill-holes as a user runs them: the JSON of the
// seed paper's Table 2 and the mesh written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "e2e/run_command.h"
#include "io/mesh_io.h"
#include "mesh/mesh_stats.h"
#include "e2e/cli_fixtures.h"
#include "test_support.h"

using namespace lithoscan;
using lithoscan::test::cli;
using lithoscan::test::openCube;
using lithoscan::test::runCommand;

TEST(CliFillHoles, ClosesACubeAndKeepsTheLabels) {
    test::ScratchDir dir;
    const std::string in = (dir / "open.ply").string(), out = (dir / "closed.ply").string();
    writeMesh(in, openCube());
    auto r = cli("fill-holes '" + in + "' -o '" + out + "' --json", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["holes_found"], 1);
    EXPECT_EQ(j["holes_filled"], 1);
    // Four edges of length 1: the couple across the diagonal gives one candidate, the face's
    // centre, 0.71 from the corners, which the sphere rule (0.5) keeps; the patch is its fan.
    EXPECT_EQ(j["new_points"], 1);
    EXPECT_EQ(j["new_triangles"], 4);
    EXPECT_EQ(j["nested_loops"], 0);
    EXPECT_EQ(j["band_loops"], 0);
    EXPECT_GE(j["seconds"].get<double>(), 0.0);
    EXPECT_EQ(j["topology"]["boundary_loops"], 0);
    EXPECT_EQ(j["topology"]["inconsistent_edges"], 0);
    const IndexedMesh m = readMesh(out);
    ASSERT_EQ(m.triangles.size(), 14u);
    ASSERT_TRUE(m.hasFaceLabels());
    for (std::size_t f = 0; f < 10; ++f) EXPECT_EQ(m.faceLabels[f], openCube().faceLabels[f]);
    for (std::size_t f = 10; f < 14; ++f) EXPECT_EQ(m.faceLabels[f], kLabelFilled);
    ASSERT_EQ(m.vertices.size(), 9u);
    EXPECT_NEAR(m.vertices.position(8).x(), 1.f, 1e-6f);  // on the missing face's plane
    const MeshStats s = computeMeshStats(m);
    ASSERT_TRUE(s.volume.has_value());
    EXPECT_NEAR(*s.volume, 1.0, 1e-5);
    // The limit leaves it open; plain output names the counts.
    r = cli("fill-holes '" + in + "' -o '" + out + "' --max-hole-edges 3", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("0 of 1 holes filled (1 over the limit)"), std::string::npos) << r.out;
    EXPECT_EQ(readMesh(out).triangles.size(), 10u);
    // Usage faults.
    EXPECT_EQ(cli("fill-holes '" + in + "' -o '" + out + "' --smooth -1", dir).exitCode, 2);
    EXPECT_EQ(cli("fill-holes '" + in + "'", dir).exitCode, 2);
}

TEST(CliFillHoles, ReconstructFillsTheHolesOfAScanWithDropouts) {
    // Dropouts of 1.5 mm radius at 0.3 mm spacing: holes ten spacings across, which the
    // reconstruction leaves open (it closes the gaps of a few spacings that irregular samples
    // leave, and the dropouts of 1 mm that this test used before came down to those).
    test::ScratchDir dir;
    const std::string pts = (dir / "pts.ply").string(), mesh = (dir / "mesh.ply").string(),
                      open = (dir / "open.ply").string(), filled = (dir / "filled.ply").string();
    auto r = cli("synth --type pot-fragment --seed 3 --length 30 --mesh '" + (dir / "truth.ply").string() +
                     "' --points '" + pts + "' --spacing 0.3 --noise 0.01 --dropout 0.02 --dropout-radius 1.5",
                 dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = cli("reconstruct '" + pts + "' -o '" + open + "' --json", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const int openLoops = nlohmann::json::parse(r.out)["topology"]["boundary_loops"].get<int>();
    ASSERT_GT(openLoops, 0) << "the dropouts should leave holes";
    r = cli("reconstruct '" + pts + "' -o '" + mesh + "' --fill-holes --fair --json", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["hole_filling"]["holes_found"].get<int>(), openLoops);
    EXPECT_EQ(j["hole_filling"]["holes_filled"].get<int>(), openLoops);
    EXPECT_GT(j["hole_filling"]["new_triangles"].get<int>(), 0);
    EXPECT_EQ(j["topology"]["boundary_loops"], 0);
    EXPECT_EQ(j["topology"]["non_manifold_edges"], 0);
    EXPECT_EQ(j["topology"]["inconsistent_edges"], 0);
    // fill-holes on the open mesh gives the same counts.
    r = cli("fill-holes '" + open + "' -o '" + filled + "' --fair --smooth 5 --json", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["holes_filled"].get<int>(), openLoops);
    EXPECT_EQ(computeMeshStats(readMesh(filled)).boundaryLoops, 0u);
}
