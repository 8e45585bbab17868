// Real consumers read our exports. A small case (data/lshape, one iteration)
// goes through the real executables data_input -> pre_process -> mesh2d -> post_process -> fem2d;
// then Python's meshio and VTK (Debian python3-meshio, python3-vtk9, run with /usr/bin/python3)
// read mesh.vtu with its cell arrays (material, region) and solution.vtu with its point arrays,
// meshio reads mesh.msh, a meshio round trip (read .vtu / .msh, write, read) keeps nodes, cells and
// tags, and FreeFem++'s readmesh loads mesh.mesh with the same counts, triangle labels (material
// ids) and edge labels (boundary groups). Every count is compared with grid.json as our own reader
// gives it. gmsh's reload of mesh.msh is checked by the pipeline and post_process tool tests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "formats/grid_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh {
namespace {

std::string text_of(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::set<int> int_set(const Json& array) {
  std::set<int> s;
  for (const auto& v : array) s.insert(v.get<int>());
  return s;
}

class Consumers : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs each test of this suite as its own process, in parallel.
    work_ = new std::string(test::scratch_dir("consumers-" + std::to_string(getpid())));
    const std::string w = *work_, src = test::source_dir();
    const std::string command =
        "set -e; '" + test::tool("data_input") + "' '" + src + "/data/lshape/problem.json' -o '" + w + "' -q; '" +
        test::tool("pre_process") + "' '" + w + "/geometry.json' -o '" + w + "/regions' --system '" + w + "/system.json' -q; " +
        "for b in '" + w + "'/regions/region-*.boundary.json; do '" + test::tool("mesh2d") +
        "' \"$b\" -o \"${b%.boundary.json}.mesh.json\" -q; done; '" + test::tool("post_process") + "' '" + w +
        "/regions/index.json' -o '" + w + "' --system '" + w + "/system.json' -q; '" + test::tool("fem2d") + "' '" + w +
        "/grid.json' '" + w + "/system.json' -o '" + w + "/solution.json' --vtu '" + w + "/solution.vtu' -q";
    status_ = test::run_command("bash -c \"" + escaped(command) + "\"", w + "/pipeline.log");
    if (status_ == 0) grid_ = new Grid(read_grid_file(w + "/grid.json"));
  }
  static void TearDownTestSuite() {
    delete grid_;
    delete work_;
  }
  static std::string escaped(const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '"' || c == '\\' || c == '$' || c == '`') out += '\\';
      out += c;
    }
    return out;
  }
  void SetUp() override { ASSERT_EQ(status_, 0) << "the pipeline failed:\n" << text_of(*work_ + "/pipeline.log"); }

  std::set<int> materials() const { return {grid_->triangle_material.begin(), grid_->triangle_material.end()}; }
  std::set<int> regions() const { return {grid_->triangle_region.begin(), grid_->triangle_region.end()}; }
  std::set<int> groups() const {
    std::set<int> s;
    for (const auto& e : grid_->boundary_edges) s.insert(e.group);
    return s;
  }

  static std::string* work_;
  static int status_;
  static Grid* grid_;
};
std::string* Consumers::work_ = nullptr;
int Consumers::status_ = -1;
Grid* Consumers::grid_ = nullptr;

TEST_F(Consumers, MeshioAndVtkReadOurVtuAndMshWithTheirArrays) {
  const std::string w = *work_, log = w + "/read_back.log", out = w + "/read_back.json";
  const int status = test::run_command("/usr/bin/python3 '" + test::source_dir() + "/tests/pipeline/consumers/read_back.py' '" + w +
                                           "' '" + w + "' > '" + out + "' 2> '" + log + "'");
  ASSERT_EQ(status, 0) << "read_back.py failed (python3-meshio and python3-vtk9 installed? scripts/install-deps):\n" << text_of(log);
  const Json r = Json::parse(text_of(out));
  const std::size_t nodes = grid_->nodes.size(), triangles = grid_->triangles.size();
  ASSERT_GT(triangles, 100u);

  const Json& mv = r.at("meshio_vtu");
  EXPECT_EQ(mv.at("points").get<std::size_t>(), nodes);
  EXPECT_EQ(mv.at("triangles").get<std::size_t>(), triangles);
  ASSERT_TRUE(mv.at("cell_data").contains("material")) << mv.dump();
  ASSERT_TRUE(mv.at("cell_data").contains("region")) << mv.dump();
  EXPECT_EQ(int_set(mv.at("cell_data").at("material")), materials());
  EXPECT_EQ(int_set(mv.at("cell_data").at("region")), regions());

  const Json& vv = r.at("vtk_vtu");
  EXPECT_EQ(vv.at("points").get<std::size_t>(), nodes);
  EXPECT_EQ(vv.at("triangles").get<std::size_t>(), triangles);
  EXPECT_EQ(vv.at("cells").get<std::size_t>(), triangles);
  ASSERT_TRUE(vv.at("cell_arrays").contains("material")) << vv.dump();
  ASSERT_TRUE(vv.at("cell_arrays").contains("region")) << vv.dump();
  EXPECT_EQ(int_set(vv.at("cell_arrays").at("material")), materials());
  EXPECT_EQ(int_set(vv.at("cell_arrays").at("region")), regions());

  // solution.vtu: fem2d's temperature at every node, read by VTK and meshio.
  const Json& vs = r.at("vtk_solution");
  EXPECT_EQ(vs.at("points").get<std::size_t>(), nodes);
  EXPECT_EQ(vs.at("triangles").get<std::size_t>(), triangles);
  ASSERT_FALSE(vs.at("point_arrays").empty()) << vs.dump();
  for (const auto& [name, a] : vs.at("point_arrays").items()) {
    EXPECT_EQ(a.at("tuples").get<std::size_t>(), nodes) << name;
  }
  // The L-shape's exact solution r^(2/3) sin(2 theta / 3) lies in [0, 2^(1/3)] on the domain.
  bool has_bounded_field = false;
  for (const auto& [name, a] : vs.at("point_arrays").items()) {
    if (a.at("min").get<double>() > -1e-3 && a.at("max").get<double>() < 1.26 + 1e-3 && a.at("max").get<double>() > 1.0) has_bounded_field = true;
  }
  EXPECT_TRUE(has_bounded_field) << "no point array looks like the L-shape temperature: " << vs.dump();
  EXPECT_EQ(r.at("meshio_solution").at("points").get<std::size_t>(), nodes);
  EXPECT_FALSE(r.at("meshio_solution").at("point_data").empty());

  // mesh.msh through meshio: the same nodes, triangles and boundary lines.
  const Json& mm = r.at("meshio_msh");
  EXPECT_EQ(mm.at("points").get<std::size_t>(), nodes);
  EXPECT_EQ(mm.at("triangles").get<std::size_t>(), triangles);
  EXPECT_EQ(mm.at("lines").get<std::size_t>(), grid_->boundary_edges.size());
}

TEST_F(Consumers, MeshioRoundTripKeepsNodesCellsAndTags) {
  const std::string w = *work_, out = w + "/read_back.json";
  if (!std::ifstream(out)) {
    ASSERT_EQ(test::run_command("/usr/bin/python3 '" + test::source_dir() + "/tests/pipeline/consumers/read_back.py' '" + w + "' '" + w +
                                "' > '" + out + "'"),
              0);
  }
  const Json r = Json::parse(text_of(out));
  for (const char* which : {"roundtrip_vtu", "roundtrip_msh"}) {
    const Json& t = r.at(which);
    EXPECT_TRUE(t.at("same_points").get<bool>()) << which;
    EXPECT_TRUE(t.at("same_cells").get<bool>()) << which;
    EXPECT_TRUE(t.at("same_tags").get<bool>()) << which << ": " << t.dump();
    for (const char* key : {"points", "triangles", "lines", "cell_data"}) {
      EXPECT_EQ(t.at("before").at(key), t.at("after").at(key)) << which << " " << key;
    }
    EXPECT_EQ(t.at("after").at("points").get<std::size_t>(), grid_->nodes.size()) << which;
    EXPECT_EQ(t.at("after").at("triangles").get<std::size_t>(), grid_->triangles.size()) << which;
  }
  // The .msh tags: gmsh:physical on the triangles carries the materials or the regions.
  EXPECT_FALSE(r.at("roundtrip_msh").at("after").at("cell_data").empty());
}

TEST_F(Consumers, FreeFemReadmeshLoadsOurMeditMeshWithCountsAndLabels) {
  const std::string w = *work_, out = w + "/readmesh.txt", log = w + "/freefem.log";
  const int status = test::run_command("cd '" + w + "' && FreeFem++ -nw -ne '" + test::source_dir() +
                                           "/tests/pipeline/consumers/readmesh.edp' -m '" + w + "/mesh.mesh' -o '" + out + "'",
                                       log);
  ASSERT_EQ(status, 0) << text_of(log);
  std::ifstream f(out);
  std::size_t nv = 0, nt = 0, nbe = 0;
  ASSERT_TRUE(f >> nv >> nt >> nbe) << text_of(log);
  EXPECT_EQ(nv, grid_->nodes.size());
  EXPECT_EQ(nt, grid_->triangles.size());
  EXPECT_EQ(nbe, grid_->boundary_edges.size());
  std::set<int> tri_labels, edge_labels;
  for (std::size_t i = 0; i < nt; ++i) {
    int l = 0;
    ASSERT_TRUE(f >> l);
    tri_labels.insert(l);
  }
  for (std::size_t i = 0; i < nbe; ++i) {
    int l = 0;
    ASSERT_TRUE(f >> l);
    edge_labels.insert(l);
  }
  EXPECT_EQ(tri_labels, materials());
  EXPECT_EQ(edge_labels, groups());
  double area = 0;
  ASSERT_TRUE(f >> area);
  EXPECT_NEAR(area, 3.0, 1e-9) << "the L-shape's area is 3";
}

}  // namespace
}  // namespace offsetmesh
