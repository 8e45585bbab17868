// Every file in tests/fuzz_regressions/inputs/<reader>/ is fed to <reader>: it must return or throw
// offsetmesh::InputError (the exit-1 path of run_tool), never another exception or a crash. Under
// scripts/test-sanitize the same files are also checked for memory errors and UB.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include "formats/boundary_file.hpp"
#include "formats/density_file.hpp"
#include "formats/geometry_file.hpp"
#include "formats/grid_file.hpp"
#include "formats/region_index_file.hpp"
#include "formats/region_mesh_file.hpp"
#include "formats/solution_file.hpp"
#include "formats/system_file.hpp"
#include "libcommon/error.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/data_input/contours_import.hpp"
#include "tools/data_input/gmsh_import.hpp"
#include "tools/data_input/iges_import.hpp"
#include "tools/data_input/poly_import.hpp"
#include "tools/data_input/problem_reader.hpp"
#include "tools/data_input/svg_import.hpp"

namespace fs = std::filesystem;
using namespace offsetmesh;

namespace {

using Reader = std::function<void(const std::string& path)>;

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// As fuzz/fuzz_node.cpp: the input is the .node file of a .poly with an empty vertex section (a
// square with a square hole on vertices 1-8). Both are put in a scratch folder under the input's
// name, so a message naming either names the input.
constexpr const char* node_poly_text =
    "0 2 0 1\n8 1\n1 1 2 1\n2 2 3 1\n3 3 4 1\n4 4 1 1\n5 5 6 2\n6 6 7 2\n7 7 8 2\n8 8 5 2\n1\n1 5 5\n";

void read_node_input(const std::string& path) {
  const fs::path dir = offsetmesh::test::scratch_dir("fuzz_regressions_node_" + fs::path(path).stem().string());
  const fs::path node = dir / fs::path(path).filename().replace_extension(".node");
  fs::copy_file(path, node, fs::copy_options::overwrite_existing);
  const fs::path poly = fs::path(node).replace_extension(".poly");
  std::ofstream(poly, std::ios::binary) << node_poly_text;
  data_input::import_poly(poly.string(), node_poly_text);
}

const std::map<std::string, Reader>& readers() {
  static const std::map<std::string, Reader> table = {
      {"geometry", [](const std::string& p) { read_geometry_file(p); }},
      {"boundary", [](const std::string& p) { read_boundary_file(p); }},
      {"region_mesh", [](const std::string& p) { read_region_mesh_file(p); }},
      {"grid", [](const std::string& p) { read_grid_file(p); }},
      {"density", [](const std::string& p) { read_density_file(p); }},
      {"system", [](const std::string& p) { read_system_file(p); }},
      {"solution", [](const std::string& p) { read_solution_file(p); }},
      {"region_index", [](const std::string& p) { read_region_index_file(p); }},
      {"poly", [](const std::string& p) { data_input::import_poly(p, file_text(p)); }},
      {"node", read_node_input},
      {"iges", [](const std::string& p) { data_input::import_iges(p); }},
      {"svg", [](const std::string& p) { data_input::import_svg(p, file_text(p)); }},
      {"gmsh", [](const std::string& p) { data_input::import_gmsh(p, file_text(p)); }},
      {"problem", [](const std::string& p) { data_input::read_problem(p, read_json_file(p)); }},
      {"contours", [](const std::string& p) { data_input::import_contours(p, read_json_file(p)); }},
  };
  return table;
}

fs::path inputs_dir() { return fs::path(offsetmesh::test::source_dir()) / "tests/fuzz_regressions/inputs"; }

}  // namespace

TEST(FuzzRegressions, EveryReaderHasAnInputFolder) {
  for (const auto& [name, reader] : readers()) EXPECT_TRUE(fs::is_directory(inputs_dir() / name)) << name;
}

TEST(FuzzRegressions, EachInputGivesSuccessOrInputError) {
  int files = 0;
  for (const auto& [name, reader] : readers()) {
    if (!fs::is_directory(inputs_dir() / name)) continue;
    for (const auto& entry : fs::directory_iterator(inputs_dir() / name)) {
      if (!entry.is_regular_file()) continue;
      ++files;
      const std::string path = entry.path().string();
      try {
        reader(path);
      } catch (const InputError& e) {
        // The message must name the file so the user can find it (the .node input: by its stem,
        // the message may name the .poly beside it).
        const std::string named = name == "node" ? entry.path().stem().string() : entry.path().filename().string();
        EXPECT_NE(std::string(e.what()).find(named), std::string::npos)
            << name << ": " << path << ": InputError does not name the file: " << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << ": " << path << ": threw a non-InputError exception: " << e.what();
      }
    }
  }
  EXPECT_GE(files, static_cast<int>(readers().size()));
}
