#include "libcommon/cli.hpp"

#include <cstdlib>
#include <iostream>

#include "libcommon/encoding.hpp"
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
  app.add_flag("-q,--quiet", common.quiet, "no messages except warnings and errors");
  std::string encoding;
  app.add_option("--encoding", encoding,
                 "large arrays of the stage files written: text, binary (raw little-endian blocks) or auto "
                 "(binary from 100k entries); default $OFFSETMESH_ENCODING, else auto")
      ->check([](const std::string& value) {
        try {
          parse_encoding(value);
          return std::string();
        } catch (const UsageError&) {
          return value + ": expected " + encoding_names;
        }
      })
      ->type_name("TEXT:{text,binary,auto}");
  try {
    setup(app);
    app.parse(argc, argv);
    // The --encoding flag sets the variable the writers read, so every writer of this tool obeys it.
    if (!encoding.empty()) {
      ::setenv(encoding_environment_variable, encoding.c_str(), 1);
    } else if (const char* v = std::getenv(encoding_environment_variable); v != nullptr && *v != '\0') {
      parse_encoding(v, encoding_environment_variable);  // a bad value is a usage error now, not at the first write
    }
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
