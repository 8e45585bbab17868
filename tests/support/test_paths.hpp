// Where tests find their inputs. A test that cannot find its input fails; it never skips.
#pragma once

#include <string>

namespace offsetmesh::test {

std::string source_dir();      // the repository root
std::string bin_dir();         // build/bin, where the six tools are
std::string tool(const std::string& name);  // bin_dir() + "/" + name
// ../shared/cases next to the repository root; throws (failing the test) when it is missing.
std::string shared_cases_dir();
// A fresh empty scratch folder for one test, under the build tree.
std::string scratch_dir(const std::string& test_name);
// Runs a shell command, returns its exit status (0..255); stdout+stderr go to `log_path` if given.
int run_command(const std::string& command, const std::string& log_path = "");

}  // namespace offsetmesh::test
