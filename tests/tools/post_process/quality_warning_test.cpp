// The final mesh's quality warning, through the stages as a user runs them: a 1e5:1 strip and a
// hole 5e-6 from the edge mesh with angles far below 10 degrees; post_process -q says so on stderr
// (a warning is never silenced by -q) naming the place, the region, the material and the likely
// cause, and records the same line in mesh-stats.json "warnings". A good mesh has none.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "libcommon/atomic_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"

using namespace offsetmesh;
namespace fs = std::filesystem;

namespace {

struct Meshed {
  std::string log;   // post_process's stderr and stdout
  Json stats;        // mesh-stats.json
};

// data_input, pre_process, mesh2d on every region, then post_process -q.
Meshed mesh_problem(const std::string& name, const std::string& problem) {
  const std::string w = test::scratch_dir(name);
  write_file_atomic(w + "/problem.json", problem);
  const std::string stage_log = w + "/stages.txt";
  EXPECT_EQ(test::run_command(test::tool("data_input") + " " + w + "/problem.json -o " + w + " -q", stage_log), 0)
      << read_file_text(stage_log);
  EXPECT_EQ(test::run_command(test::tool("pre_process") + " " + w + "/geometry.json -o " + w + "/regions -q", stage_log), 0)
      << read_file_text(stage_log);
  for (const auto& entry : fs::directory_iterator(w + "/regions")) {
    const std::string path = entry.path().string();
    if (path.size() < 14 || path.substr(path.size() - 14) != ".boundary.json") continue;
    const std::string mesh = path.substr(0, path.size() - 14) + ".mesh.json";
    EXPECT_EQ(test::run_command(test::tool("mesh2d") + " " + path + " -o " + mesh + " -q", stage_log), 0)
        << read_file_text(stage_log);
  }
  Meshed m;
  const std::string log = w + "/post_process.txt";
  EXPECT_EQ(test::run_command(test::tool("post_process") + " " + w + "/regions/index.json -o " + w + " -q --exports none --no-picture", log), 0)
      << read_file_text(log);
  m.log = read_file_text(log);
  m.stats = Json::parse(read_file_text(w + "/mesh-stats.json"));
  return m;
}

const char* strip = R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 5,
  "entities": [{"name": "strip", "type": "rectangle", "min": [0, 0], "max": [1, 0.00001]}]})";

const char* hole_near_edge = R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 50,
  "entities": [{"name": "box", "type": "rectangle", "min": [0, 0], "max": [10, 10]},
               {"name": "hole", "type": "circle", "center": [1.000005, 5], "radius": 1}],
  "holes": ["hole"]})";

const char* square = R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 10,
  "entities": [{"name": "box", "type": "rectangle", "min": [0, 0], "max": [1, 1]}]})";

void expect_warning(const Meshed& m, const std::string& place) {
  const std::string prefix = "[post_process] warning: mesh quality: ";
  const auto at = m.log.find(prefix);
  ASSERT_NE(at, std::string::npos) << "no quality warning under -q:\n" << m.log;
  const std::string line = m.log.substr(at + prefix.size() - 14, m.log.find('\n', at) - at - prefix.size() + 14);
  EXPECT_NE(line.find("below 10 deg"), std::string::npos) << line;
  EXPECT_NE(line.find("at (" + place), std::string::npos) << line;
  EXPECT_NE(line.find("in region 1"), std::string::npos) << line;
  EXPECT_NE(line.find("(material "), std::string::npos) << line;
  EXPECT_NE(line.find("thin strip, a hole very near an edge"), std::string::npos) << line;
  ASSERT_EQ(m.stats["warnings"].size(), 1u) << m.stats.dump(2);
  EXPECT_EQ(m.stats["warnings"][0].get<std::string>(), line);
  EXPECT_LT(m.stats["min_angle_deg"].get<double>(), 10);
}

TEST(QualityWarning, ThinStripIsWarnedAboutEvenUnderQuiet) {
  expect_warning(mesh_problem("quality_warning_strip", strip), "0.");  // somewhere along x in [0, 1]
}

TEST(QualityWarning, HoleVeryNearTheEdgeIsWarnedAbout) {
  expect_warning(mesh_problem("quality_warning_hole", hole_near_edge), "");  // near x = 0, y = 5
}

TEST(QualityWarning, AGoodMeshHasNoWarning) {
  const Meshed m = mesh_problem("quality_warning_none", square);
  EXPECT_EQ(m.log.find("warning"), std::string::npos) << m.log;
  EXPECT_TRUE(m.stats["warnings"].is_array());
  EXPECT_TRUE(m.stats["warnings"].empty());
  EXPECT_GE(m.stats["min_angle_deg"].get<double>(), 10);
}

}  // namespace
