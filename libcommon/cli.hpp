// The one vocabulary of options shared by all six tools, and the single try/catch at main's boundary.
//
// Every tool has: --help, --help-all, --version, -o/--output, -v/--verbose (per-phase timings on stderr),
// -q/--quiet (no messages except warnings and errors), --encoding (how the large arrays of the stage
// files it writes are stored: text, binary or auto; formats/README.md, "Binary encoding").
// `-o -` means stdout for a tool that writes one file and is a usage error for a tool that writes a
// folder. A number option given NaN or an infinity (nan, inf, 1e999) is a usage error. Echoed values
// are shortened in messages (shorten_for_message). Exit status: 0 ok, 1 bad input or failed
// computation, 2 usage.
//
// Options come in two tiers: --help lists the options a user needs (CLI11's default group,
// "Options"); a tool puts its tuning knobs in named groups (option->group("Quality pass")), which
// --help-all lists too, each option with its default.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace offsetmesh {

struct CommonOptions {
  std::string output;  // -o: the output file ("-": stdout) or folder, by the tool's OutputKind
  bool verbose = false;
  bool quiet = false;
};

// What -o names: one file (then "-" writes it to stdout) or a folder of several files ("-" refused).
enum class OutputKind { file, folder };

// Builds a CLI11 app with the common options (-o required), lets `setup` add the tool's own
// options, parses, then calls `run`. Returns the process exit status: 0, 1 (InputError or any
// std::exception from the computation) or 2 (usage).
int run_tool(int argc, char** argv, const std::string& tool_name, const std::string& description, OutputKind output,
             const std::function<void(CLI::App&)>& setup, const std::function<void(const CommonOptions&)>& run);

// The message with every run of number characters longer than 32, and every other word longer
// than 200 characters, cut to its start and its length ("1000000000000000...(301 characters)"): a
// 300-digit value is not echoed whole.
std::string shorten_for_message(const std::string& message);

}  // namespace offsetmesh
