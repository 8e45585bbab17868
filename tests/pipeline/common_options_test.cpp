// The options every tool shares (libcommon/cli), run through the six executables: `-o -` writes
// stdout where a tool writes one file and is a usage error (exit 2, no folder named "-") where it
// writes a folder, and --help says which; NaN and infinite number options are usage errors; a
// 300-digit value is not echoed whole.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "libcommon/cli.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::test {
namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int status = 0;
  std::string out, err;
};

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `tool args` in `dir` (so a folder named "-" would appear there).
ToolRun run_in(const std::string& dir, const std::string& name, const std::string& args) {
  ToolRun r;
  r.status = run_command("cd " + dir + " && " + tool(name) + " " + args + " >stdout.txt 2>stderr.txt");
  r.out = text_of(dir + "/stdout.txt");
  r.err = text_of(dir + "/stderr.txt");
  return r;
}

// Each tool with arguments that get past its required positionals (the files need not exist: the
// options are checked first) and one floating-point option.
struct ToolCase {
  const char* name;
  const char* positionals;
  const char* float_option;
  bool writes_folder;
};

const ToolCase tools[] = {
    {"data_input", "problem.json", "--gap-spacings", true},
    {"pre_process", "geometry.json", nullptr, true},
    {"mesh2d", "region-1.boundary.json", "--gradation", false},
    {"post_process", "index.json", nullptr, true},
    {"fem2d", "grid.json system.json", "--dt", false},
    {"assess", "grid.json solution.json system.json", "--min-size", true},
};

TEST(CommonOptions, DashOutputIsStdoutForOneFileAndRefusedForAFolder) {
  for (const ToolCase& t : tools) {
    const std::string dir = scratch_dir(std::string("common_options_dash_") + t.name);
    for (const char* f : {"problem.json", "geometry.json", "region-1.boundary.json", "index.json"})
      std::ofstream(dir + "/" + f) << "{}";
    const ToolRun help = run_in(dir, t.name, "--help");
    ASSERT_EQ(help.status, 0) << t.name;
    if (t.writes_folder) {
      EXPECT_NE(help.out.find("'-' is refused"), std::string::npos) << t.name << "\n" << help.out;
      const ToolRun r = run_in(dir, t.name, std::string(t.positionals) + " -o -");
      EXPECT_EQ(r.status, 2) << t.name << ": " << r.err;
      EXPECT_NE(r.err.find("'-' (stdout) cannot hold them"), std::string::npos) << t.name << ": " << r.err;
      EXPECT_FALSE(fs::exists(dir + "/-")) << t.name << " made a folder named '-'";
    } else {
      EXPECT_NE(help.out.find("'-': stdout"), std::string::npos) << t.name << "\n" << help.out;
    }
  }
}

TEST(CommonOptions, NonFiniteNumbersAreUsageErrors) {
  for (const ToolCase& t : tools) {
    if (t.float_option == nullptr) continue;
    const std::string dir = scratch_dir(std::string("common_options_nan_") + t.name);
    std::ofstream(dir + "/region-1.boundary.json") << "{}";
    for (const char* value : {"nan", "inf", "-Infinity", "1e999"}) {
      const ToolRun r = run_in(dir, t.name, std::string(t.positionals) + " -o out " + t.float_option + " " + value);
      EXPECT_EQ(r.status, 2) << t.name << " " << t.float_option << " " << value << ": " << r.err;
      // "nan is not a finite number", or a range check's message, which comes first.
      EXPECT_NE(r.err.find(t.float_option), std::string::npos) << t.name << ": " << r.err;
    }
  }
}

TEST(CommonOptions, LongValuesAreShortenedInMessages) {
  const std::string digits(300, '7');
  const std::string dir = scratch_dir("common_options_long");
  const ToolRun r = run_in(dir, "fem2d", "grid.json system.json -o out --steps " + digits);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.find(digits.substr(0, 40)), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(300 characters)"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 400u) << r.err;
  EXPECT_EQ(shorten_for_message("value 1.5 for /a/b/region-12.mesh.json"), "value 1.5 for /a/b/region-12.mesh.json");
  EXPECT_EQ(shorten_for_message("x " + digits), "x 7777777777777777...(300 characters)");
}

}  // namespace
}  // namespace offsetmesh::test
