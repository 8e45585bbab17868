// Errors shared by every stage. Library code throws; only main() catches (see cli.hpp), and maps
// InputError to exit status 1 and UsageError to exit status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace offsetmesh {

// Bad data or a failed computation. The message is a sentence for the user: it names the file,
// the entity (loop, segment, node, key) and what is wrong, and where it can, what to do.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The command line itself is wrong (unknown option, missing argument).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws InputError(message) unless condition holds.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

}  // namespace offsetmesh
