// The one vocabulary of options shared by all six tools, and the single try/catch at main's boundary.
//
// Every tool has: --help, --version, -o/--output, -v/--verbose (per-phase timings on stderr),
// -q/--quiet, --encoding (how the large arrays of the stage files it writes are stored: text,
// binary or auto; formats/README.md, "Binary encoding"). Exit status: 0 ok, 1 bad input or failed
// computation, 2 usage.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace offsetmesh {

struct CommonOptions {
  std::string output;  // -o: output file or folder, tool-specific meaning; "-" means stdout
  bool verbose = false;
  bool quiet = false;
};

// Builds a CLI11 app with the common options, lets `setup` add the tool's own options, parses,
// then calls `run`. Returns the process exit status: 0, 1 (InputError or any std::exception from
// the computation) or 2 (usage). `output_required` makes -o mandatory.
int run_tool(int argc, char** argv, const std::string& tool_name, const std::string& description,
             bool output_required, const std::function<void(CLI::App&)>& setup,
             const std::function<void(const CommonOptions&)>& run);

}  // namespace offsetmesh
