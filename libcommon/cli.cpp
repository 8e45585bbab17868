#include "libcommon/cli.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <vector>

#include "libcommon/encoding.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"

namespace offsetmesh {

namespace {

constexpr std::size_t longest_number_echo = 32;
constexpr std::size_t longest_word_echo = 200;

bool number_char(char c) { return (c >= '0' && c <= '9') || c == '.' || c == '+' || c == '-' || c == 'e' || c == 'E'; }

std::string cut(const std::string& run, std::size_t keep) {
  return run.substr(0, keep) + "...(" + std::to_string(run.size()) + " characters)";
}

// The check every floating-point option gets: a value that reads as a number must be finite.
CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& value) {
        const char* text = value.c_str();
        char* end = nullptr;
        const double x = std::strtod(text, &end);
        if (end != text && *end == '\0' && !std::isfinite(x))
          return shorten_for_message(value) + " is not a finite number";
        return std::string();
      },
      "");
}

void refuse_non_finite_numbers(CLI::App& app) {
  for (CLI::Option* option : app.get_options())
    if (option->get_type_name().rfind("FLOAT", 0) == 0) option->check(finite_number());
}

// The group CLI11 puts an option in unless told otherwise: the options a user needs.
const std::string user_group = "Options";

// --help: the positionals and the user group, then a line naming the tuning groups; --help-all:
// every group (CLI11's own layout).
class TieredFormatter : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    if (mode != CLI::AppFormatMode::Normal) return CLI::Formatter::make_help(app, name, mode);
    std::string tuning_groups;
    for (const std::string& group : app->get_groups())
      if (group != user_group && !group.empty() && !group_options(app, group).empty())
        tuning_groups += (tuning_groups.empty() ? "" : ", ") + group;
    std::string out = make_description(app) + make_usage(app, name) + make_positionals(app);
    out += make_group(user_group, false, group_options(app, user_group));
    if (!tuning_groups.empty()) out += "\nTuning options (" + tuning_groups + "): --help-all\n";
    const std::string footer = make_footer(app);
    return footer.empty() && !tuning_groups.empty() ? out : out + "\n" + footer;
  }

 private:
  static std::vector<const CLI::Option*> group_options(const CLI::App* app, const std::string& group) {
    return app->get_options([&group](const CLI::Option* o) { return o->get_group() == group && o->nonpositional(); });
  }
};

}  // namespace

std::string shorten_for_message(const std::string& message) {
  std::string out;
  std::size_t i = 0;
  while (i < message.size()) {
    if (number_char(message[i])) {
      std::size_t j = i;
      while (j < message.size() && number_char(message[j])) ++j;
      const std::string run = message.substr(i, j - i);
      const auto digits = std::count_if(run.begin(), run.end(), [](char c) { return c >= '0' && c <= '9'; });
      out += run.size() > longest_number_echo && digits > 16 ? cut(run, 16) : run;
      i = j;
    } else if (!std::isspace(static_cast<unsigned char>(message[i]))) {
      std::size_t j = i;
      while (j < message.size() && !std::isspace(static_cast<unsigned char>(message[j])) && !number_char(message[j])) ++j;
      // A word: letters and the numbers inside it, up to the next space.
      std::size_t k = i;
      while (k < message.size() && !std::isspace(static_cast<unsigned char>(message[k]))) ++k;
      if (k - i > longest_word_echo) {
        out += cut(message.substr(i, k - i), 60);
        i = k;
      } else {
        out += message.substr(i, j - i);
        i = j;
      }
    } else {
      out += message[i++];
    }
  }
  return out;
}

int run_tool(int argc, char** argv, const std::string& tool_name, const std::string& description, OutputKind output,
             const std::function<void(CLI::App&)>& setup, const std::function<void(const CommonOptions&)>& run) {
  set_log_tool(tool_name);
  CLI::App app{description, tool_name};
  app.formatter(std::make_shared<TieredFormatter>());
  app.set_help_all_flag("--help-all", "Print every option, the tuning groups too, and exit");
  app.set_version_flag("--version", std::string(tool_name) + " (offsetmesh) " OFFSETMESH_VERSION);
  CommonOptions common;
  app.add_option("-o,--output", common.output,
                 output == OutputKind::file ? "output file ('-': stdout)"
                                            : "output folder ('-' is refused: this tool writes several files)")
      ->required();
  app.add_flag("-v,--verbose", common.verbose, "per-phase timings and details on stderr");
  app.add_flag("-q,--quiet", common.quiet, "no messages except warnings and errors");
  std::string encoding;
  app.add_option("--encoding", encoding,
                 "large arrays of the stage files written: text, binary (raw little-endian blocks) or auto "
                 "(binary from 20k entries); default $OFFSETMESH_ENCODING, else auto")
      ->check([](const std::string& value) {
        try {
          parse_encoding(value);
          return std::string();
        } catch (const UsageError&) {
          return shorten_for_message(value) + ": expected " + encoding_names;
        }
      })
      ->type_name("TEXT:{text,binary,auto}");
  try {
    setup(app);
    refuse_non_finite_numbers(app);
    app.parse(argc, argv);
    if (output == OutputKind::folder && common.output == "-")
      throw UsageError("-o names the output folder, which gets several files; '-' (stdout) cannot hold them");
    // The --encoding flag sets the variable the writers read, so every writer of this tool obeys it.
    if (!encoding.empty()) {
      ::setenv(encoding_environment_variable, encoding.c_str(), 1);
    } else if (const char* v = std::getenv(encoding_environment_variable); v != nullptr && *v != '\0') {
      parse_encoding(v, encoding_environment_variable);  // a bad value is a usage error now, not at the first write
    }
  } catch (const CLI::ParseError& e) {
    // --help and --version come through here with exit code 0.
    if (e.get_exit_code() == 0) return app.exit(e);
    const std::string message = shorten_for_message(e.what());
    const bool named = message.rfind(tool_name + ":", 0) == 0;  // CLI11 names the app in some messages
    std::cerr << (named ? "" : tool_name + ": ") << message << "\nRun with --help for more information.\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << tool_name << ": " << shorten_for_message(e.what()) << "\n";
    return 2;
  }
  set_verbosity(common.quiet ? Verbosity::quiet : common.verbose ? Verbosity::verbose : Verbosity::normal);
  try {
    run(common);
  } catch (const UsageError& e) {
    std::cerr << tool_name << ": " << shorten_for_message(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << tool_name << ": error: " << shorten_for_message(e.what()) << "\n";
    return 1;
  }
  return 0;
}

}  // namespace offsetmesh
