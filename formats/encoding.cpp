#include "formats/encoding.hpp"

#include <cstdlib>

#include "libcommon/error.hpp"

namespace offsetmesh {

Encoding resolve_encoding(Encoding requested) {
  if (requested != Encoding::from_environment) return requested;
  const char* v = std::getenv(encoding_environment_variable);
  if (v == nullptr || *v == '\0') return Encoding::automatic;
  return parse_encoding(v, encoding_environment_variable);
}

bool writes_binary(Encoding requested, std::size_t entries) {
  switch (resolve_encoding(requested)) {
    case Encoding::text: return false;
    case Encoding::binary: return true;
    default: return entries >= binary_threshold_entries;
  }
}

}  // namespace offsetmesh
