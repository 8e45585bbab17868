#include "libcommon/cli.hpp"

#include <iostream>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"

namespace offsetmesh {

int run_tool(int argc, char** argv, const std::string& tool_name, const std::string& description,
             bool output_required, const std::function<void(CLI::App&)>& setup,
             const std::function<void(const CommonOptions&)>& run) {
  set_log_tool(tool_name);
  CLI::App app{description, tool_name};
  app.set_version_flag("--version", std::string(tool_name) + " (offsetmesh) " OFFSETMESH_VERSION);
  CommonOptions common;
  auto* out = app.add_option("-o,--output", common.output, "output file or folder ('-' for stdout)");
  if (output_required) out->required();
  app.add_flag("-v,--verbose", common.verbose, "per-phase timings and details on stderr");
  app.add_flag("-q,--quiet", common.quiet, "no messages except errors");
  try {
    setup(app);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version come through here with exit code 0.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const UsageError& e) {
    std::cerr << tool_name << ": " << e.what() << "\n";
    return 2;
  }
  set_verbosity(common.quiet ? Verbosity::quiet : common.verbose ? Verbosity::verbose : Verbosity::normal);
  try {
    run(common);
  } catch (const UsageError& e) {
    std::cerr << tool_name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << tool_name << ": error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace offsetmesh
