#include "tests/support/test_paths.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace offsetmesh::test {

std::string source_dir() { return OFFSETMESH_SOURCE_DIR; }
std::string bin_dir() { return std::string(OFFSETMESH_BINARY_DIR) + "/bin"; }
std::string tool(const std::string& name) { return bin_dir() + "/" + name; }

std::vector<std::string> folder_entries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string shared_cases_dir() {
  const std::filesystem::path cases = std::filesystem::path(source_dir()).parent_path() / "shared" / "cases";
  if (!std::filesystem::is_directory(cases))
    throw std::runtime_error("external test cases not found at " + cases.string() +
                             " (../shared/cases beside the repository); these tests fail rather than skip");
  return cases.string();
}

std::string scratch_dir(const std::string& test_name) {
  const std::filesystem::path dir = std::filesystem::path(OFFSETMESH_BINARY_DIR) / "test-scratch" / test_name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

int run_command(const std::string& command, const std::string& log_path) {
  const std::string full = log_path.empty() ? command : "(" + command + ") >'" + log_path + "' 2>&1";
  const int status = std::system(full.c_str());
  if (status == -1) return 255;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 255;
}

}  // namespace offsetmesh::test
