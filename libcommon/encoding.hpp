// The names of the stage files' encodings (formats/README.md, "Binary encoding") and the variable
// that sets them for a whole process: one parser shared by every tool's --encoding check
// (libcommon/cli.cpp) and the writers (formats/encoding.hpp).
#pragma once

#include <string>
#include <string_view>

namespace offsetmesh {

enum class Encoding {
  from_environment,  // OFFSETMESH_ENCODING=text|binary|auto if set, else automatic (the default)
  automatic,         // binary when the file's bulk arrays hold >= binary_threshold_entries entries
  text,              // JSON text throughout
  binary,            // every bulk array as a raw-le block
};

// The environment variable that sets the encoding of every writer given Encoding::from_environment.
inline constexpr const char* encoding_environment_variable = "OFFSETMESH_ENCODING";

// The accepted names, for messages.
inline constexpr const char* encoding_names = "text, binary or auto";

// "text", "binary", "auto" (also "automatic"); anything else throws UsageError naming `source`
// (the flag or the environment variable) and the value.
Encoding parse_encoding(std::string_view value, const std::string& source = "--encoding");

}  // namespace offsetmesh
