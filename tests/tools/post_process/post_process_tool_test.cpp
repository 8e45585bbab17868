// The post_process executable on region mesh files written by the formats library: outputs exist
// and agree (grid file, msh, vtu, medit, png), bandwidth recorded, bad input exits 1 naming the
// file, usage errors exit 2, and a failed run leaves no output behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "formats/grid_file.hpp"
#include "formats/region_mesh_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/post_process/gmsh_reload.hpp"
#include "tests/tools/post_process/lattice_regions.hpp"

using namespace offsetmesh;
namespace fs = std::filesystem;

namespace {

constexpr int n = 10;

// W/regions/index.json plus two region meshes; returns W.
std::string write_two_region_case(const std::string& name) {
  const std::string w = test::scratch_dir(name);
  fs::create_directories(w + "/regions");
  write_region_mesh_file(w + "/regions/region-1.mesh.json", test::lattice_region(1, 0, n, n, 0.1, 2 * n + 1, false, true));
  write_region_mesh_file(w + "/regions/region-2.mesh.json", test::lattice_region(2, n, 2 * n, n, 0.1, 2 * n + 1, true, false));
  const Json index = {
      {"format", "offsetmesh-region-index"},
      {"version", 1},
      {"regions",
       {{{"id", 1}, {"name", "left"}, {"material", "material-1"}, {"boundary", "region-1.boundary.json"}, {"mesh", "region-1.mesh.json"}, {"area", 1.0}},
        {{"id", 2}, {"name", "right"}, {"material", "material-2"}, {"boundary", "region-2.boundary.json"}, {"mesh", "region-2.mesh.json"}, {"area", 1.0}}}},
      {"domain_area", 2.0},
      {"groups", {{{"id", 1}, {"name", "wall"}}}},
      {"sources", Json::array()}};
  write_file_atomic(w + "/regions/index.json", index.dump(2));
  return w;
}

}  // namespace

TEST(PostProcessTool, WritesConsistentOutputs) {
  const std::string w = write_two_region_case("PostProcessTool.Writes");
  const std::string log = w + "/log.txt";
  ASSERT_EQ(test::run_command(test::tool("post_process") + " " + w + "/regions/index.json -o " + w + " -v", log), 0)
      << read_file_text(log);
  for (const char* f : {"grid.json", "mesh.msh", "mesh.vtu", "mesh.mesh", "mesh.png"}) EXPECT_TRUE(fs::exists(w + "/" + f)) << f;
  const Grid g = read_grid_file(w + "/grid.json");
  EXPECT_EQ(g.nodes.size(), std::size_t((2 * n + 1) * (n + 1)));
  EXPECT_EQ(g.triangles.size(), std::size_t(4 * n * n));
  EXPECT_GT(g.bandwidth_before, 0);
  EXPECT_LE(g.bandwidth_after, g.bandwidth_before);
  EXPECT_NE(read_file_text(log).find("bandwidth before RCM"), std::string::npos);
  // mesh.vtu is well-formed XML with one cell per triangle (Python's XML parser as the judge).
  const std::string check_vtu =
      "python3 -c \"import sys, xml.etree.ElementTree as E; p = E.parse(sys.argv[1]).getroot().find('UnstructuredGrid/Piece'); "
      "print(p.get('NumberOfPoints'), p.get('NumberOfCells'))\" '" + w + "/mesh.vtu'";
  ASSERT_EQ(test::run_command(check_vtu, w + "/vtu.txt"), 0) << read_file_text(w + "/vtu.txt");
  EXPECT_EQ(read_file_text(w + "/vtu.txt"), std::to_string(g.nodes.size()) + " " + std::to_string(g.triangles.size()) + "\n");
  const auto counts = test::gmsh_reload(w + "/mesh.msh", w);
  ASSERT_TRUE(counts.ok) << counts.log;
  EXPECT_EQ(counts.nodes, g.nodes.size());
  EXPECT_EQ(counts.triangles, g.triangles.size());
  EXPECT_EQ(counts.lines, g.boundary_edges.size());
}

TEST(PostProcessTool, MissingRegionMeshExitsOneNamingTheFile) {
  const std::string w = write_two_region_case("PostProcessTool.Missing");
  fs::remove(w + "/regions/region-2.mesh.json");
  const std::string log = w + "/log.txt";
  EXPECT_EQ(test::run_command(test::tool("post_process") + " " + w + "/regions/index.json -o " + w, log), 1);
  EXPECT_NE(read_file_text(log).find("region-2.mesh.json"), std::string::npos) << read_file_text(log);
  for (const char* f : {"grid.json", "mesh.msh", "mesh.vtu", "mesh.mesh", "mesh.png"}) EXPECT_FALSE(fs::exists(w + "/" + f)) << f;
}

// Region meshes that break what mesh2d promises: no boundary edges, a duplicated triangle.
TEST(PostProcessTool, RegionMeshBreakingItsSpecExitsOneNamingFileAndEntity) {
  const std::string bad[][2] = {{"boundary_edges", "is not listed"}, {"triangles", "repeats triangles[0]"}};
  for (const auto& [key, expected] : bad) {
    const std::string w = write_two_region_case("PostProcessTool.Broken_" + key);
    const std::string mesh = w + "/regions/region-2.mesh.json";
    Json doc = Json::parse(read_file_text(mesh));
    if (key == "boundary_edges") doc["boundary_edges"] = Json::array();
    else doc["triangles"].push_back(doc["triangles"][0]);
    write_file_atomic(mesh, doc.dump());
    const std::string log = w + "/log.txt";
    EXPECT_EQ(test::run_command(test::tool("post_process") + " " + w + "/regions/index.json -o " + w + " -q", log), 1);
    const std::string message = read_file_text(log);
    EXPECT_NE(message.find("region-2.mesh.json: " + key), std::string::npos) << message;
    EXPECT_NE(message.find(expected), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(w + "/grid.json"));
  }
}

TEST(PostProcessTool, UsageErrorsExitTwo) {
  const std::string w = write_two_region_case("PostProcessTool.Usage");
  EXPECT_EQ(test::run_command(test::tool("post_process") + " " + w + "/regions/index.json", w + "/log1.txt"), 2);  // no -o
  EXPECT_EQ(test::run_command(test::tool("post_process") + " --no-such-option", w + "/log2.txt"), 2);
  EXPECT_EQ(test::run_command(test::tool("post_process") + " --help", w + "/log3.txt"), 0);
}

// --encoding (every tool has it, libcommon/cli): binary puts the grid's arrays in a raw-le block
// after the JSON text, text keeps them JSON; both read back to the same grid. A bad value of the
// flag or of OFFSETMESH_ENCODING is a usage error, exit 2, with nothing written.
TEST(PostProcessTool, EncodingFlagChoosesTheGridEncoding) {
  const std::string w = write_two_region_case("PostProcessTool.Encoding");
  const std::string index = w + "/regions/index.json";
  const std::string post = test::tool("post_process") + " " + index + " --no-picture";
  ASSERT_EQ(test::run_command(post + " -o " + w + "/bin --encoding binary", w + "/log1"), 0) << read_file_text(w + "/log1");
  ASSERT_EQ(test::run_command(post + " -o " + w + "/text --encoding text", w + "/log2"), 0) << read_file_text(w + "/log2");
  const std::string binary_text = read_file_text(w + "/bin/grid.json");
  const std::string plain_text = read_file_text(w + "/text/grid.json");
  EXPECT_NE(binary_text.find(std::string("\0raw-le\n", 8)), std::string::npos);
  EXPECT_EQ(plain_text.find('\0'), std::string::npos);
  const Grid a = read_grid_file(w + "/bin/grid.json"), b = read_grid_file(w + "/text/grid.json");
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) EXPECT_EQ(a.nodes[i], b.nodes[i]);
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  EXPECT_EQ(test::run_command(post + " -o " + w + "/bad1 --encoding zip", w + "/log3"), 2);
  EXPECT_EQ(test::run_command("OFFSETMESH_ENCODING=zip " + post + " -o " + w + "/bad2", w + "/log4"), 2);
  EXPECT_NE(read_file_text(w + "/log4").find("OFFSETMESH_ENCODING=zip"), std::string::npos) << read_file_text(w + "/log4");
  EXPECT_FALSE(fs::exists(w + "/bad1/grid.json"));
  EXPECT_FALSE(fs::exists(w + "/bad2/grid.json"));
}

// --exports: only the exports asked for are written (grid.json and mesh-stats.json always), each
// byte-identical to the one a default run writes; an earlier run's export that is now left out
// is removed, so no stale mesh.msh sits beside a new grid. An unknown name is a usage error.
TEST(PostProcessTool, ExportsOptionWritesOnlyTheChosenExports) {
  const std::string w = write_two_region_case("PostProcessTool.Exports");
  const std::string post = test::tool("post_process") + " " + w + "/regions/index.json --no-picture";
  ASSERT_EQ(test::run_command(post + " -o " + w + "/all", w + "/log1"), 0) << read_file_text(w + "/log1");
  ASSERT_EQ(test::run_command(post + " -o " + w + "/some --exports vtu,triangle", w + "/log2"), 0) << read_file_text(w + "/log2");
  const std::vector<std::string> written = {"grid.json", "mesh-stats.json", "mesh.vtu", "mesh.node", "mesh.ele", "mesh.poly"};
  for (const auto& f : written) {
    ASSERT_TRUE(fs::exists(w + "/some/" + f)) << f;
    EXPECT_EQ(read_file_text(w + "/some/" + f), read_file_text(w + "/all/" + f)) << f;
  }
  for (const char* f : {"mesh.msh", "mesh.mesh", "mesh.png"}) EXPECT_FALSE(fs::exists(w + "/some/" + f)) << f;

  // Into the folder of the full run: the exports left out go.
  ASSERT_EQ(test::run_command(post + " -o " + w + "/all --exports none -v", w + "/log3"), 0) << read_file_text(w + "/log3");
  for (const char* f : {"mesh.msh", "mesh.mesh", "mesh.vtu", "mesh.node", "mesh.ele", "mesh.poly"})
    EXPECT_FALSE(fs::exists(w + "/all/" + f)) << f;
  EXPECT_TRUE(fs::exists(w + "/all/grid.json"));
  EXPECT_NE(read_file_text(w + "/log3").find("not in --exports"), std::string::npos) << read_file_text(w + "/log3");

  EXPECT_EQ(test::run_command(post + " -o " + w + "/bad --exports msh,stl", w + "/log4"), 2);
  EXPECT_NE(read_file_text(w + "/log4").find("'stl'"), std::string::npos) << read_file_text(w + "/log4");
  EXPECT_FALSE(fs::exists(w + "/bad/grid.json"));
}

// --no-picture into a folder holding an earlier run's mesh.png removes it: a picture of another
// mesh must not stand beside the new grid.
TEST(PostProcessTool, NoPictureRemovesAnEarlierPicture) {
  const std::string w = write_two_region_case("PostProcessTool.NoPicture");
  const std::string post = test::tool("post_process") + " " + w + "/regions/index.json -o " + w + "/out --exports none";
  ASSERT_EQ(test::run_command(post, w + "/log1"), 0) << read_file_text(w + "/log1");
  ASSERT_TRUE(fs::exists(w + "/out/mesh.png"));
  ASSERT_EQ(test::run_command(post + " --no-picture -v", w + "/log2"), 0) << read_file_text(w + "/log2");
  EXPECT_FALSE(fs::exists(w + "/out/mesh.png"));
  EXPECT_TRUE(fs::exists(w + "/out/grid.json"));
  EXPECT_NE(read_file_text(w + "/log2").find("mesh.png (--no-picture)"), std::string::npos) << read_file_text(w + "/log2");
}

// All or nothing (libcommon/output_set.hpp): after a full run, a second run whose mesh.vtu is
// blocked by a directory exits 1 naming mesh.vtu, leaves no temporary, and leaves none of the
// first run's files beside the failure (they would look current).
TEST(PostProcessTool, BlockedOutputLeavesNoMixedSet) {
  const std::string w = write_two_region_case("PostProcessTool.BlockedOutput");
  const std::string run = test::tool("post_process") + " " + w + "/regions/index.json -o " + w;
  ASSERT_EQ(test::run_command(run, w + "/first.log"), 0) << read_file_text(w + "/first.log");
  const std::vector<std::string> set = {"grid.json", "mesh-stats.json", "mesh.msh", "mesh.mesh", "mesh.png",
                                        "mesh.node", "mesh.ele", "mesh.poly"};
  for (const auto& f : set) ASSERT_TRUE(fs::is_regular_file(w + "/" + f)) << f;
  fs::remove(w + "/mesh.vtu");
  fs::create_directory(w + "/mesh.vtu");
  ASSERT_EQ(test::run_command(run, w + "/second.log"), 1);
  const std::string log = read_file_text(w + "/second.log");
  EXPECT_NE(log.find(w + "/mesh.vtu"), std::string::npos) << log;
  for (const auto& f : set) EXPECT_FALSE(fs::exists(w + "/" + f)) << f << " of the first run is left beside the failure";
  EXPECT_TRUE(fs::is_directory(w + "/mesh.vtu"));
  for (const auto& e : fs::directory_iterator(w))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  // Unblocked, the next run writes the whole set again.
  fs::remove(w + "/mesh.vtu");
  ASSERT_EQ(test::run_command(run, w + "/third.log"), 0) << read_file_text(w + "/third.log");
  for (const auto& f : set) EXPECT_TRUE(fs::is_regular_file(w + "/" + f)) << f;
  EXPECT_TRUE(fs::is_regular_file(w + "/mesh.vtu"));
}
