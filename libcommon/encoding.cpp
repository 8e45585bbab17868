#include "libcommon/encoding.hpp"

#include "libcommon/error.hpp"

namespace offsetmesh {

Encoding parse_encoding(std::string_view value, const std::string& source) {
  if (value == "text") return Encoding::text;
  if (value == "binary") return Encoding::binary;
  if (value == "auto" || value == "automatic") return Encoding::automatic;
  throw UsageError(source + "=" + std::string(value) + ": expected " + encoding_names);
}

}  // namespace offsetmesh
