// Where tests find their inputs. A test that cannot find its input fails; it never skips.
#pragma once

#include <string>
#include <vector>

namespace offsetmesh::test {

std::string source_dir();      // the repository root
std::string bin_dir();         // build/bin, where the six tools are
std::string tool(const std::string& name);  // bin_dir() + "/" + name
// ../shared/cases next to the repository root; throws (failing the test) when it is missing.
std::string shared_cases_dir();
// A fresh empty scratch folder for one test, under the build tree.
std::string scratch_dir(const std::string& test_name);
// The names of the entries of a folder, sorted (what a test expects a tool to have left there).
std::vector<std::string> folder_entries(const std::string& dir);
// Runs a shell command, returns its exit status (0..255); stdout+stderr go to `log_path` if given.
int run_command(const std::string& command, const std::string& log_path = "");

}  // namespace offsetmesh::test
