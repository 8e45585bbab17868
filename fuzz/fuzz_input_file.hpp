// Shared by every fuzz target: the readers take a path, so each input is written to a file in
// /dev/shm (one per fuzzing process) and the reader is called on it. Contract checked: any bytes ->
// the reader returns or throws offsetmesh::InputError. Any other exception is a finding and aborts,
// so libFuzzer records the input; crashes, leaks, hangs and UB are caught by the sanitizers.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "libcommon/error.hpp"

namespace offsetmesh::fuzz {

// `suffix` matters for readers that dispatch on the file extension (.poly, .json).
inline const std::string& scratch_path(const char* suffix) {
  static const std::string path =
      "/dev/shm/offsetmesh-fuzz-" + std::to_string(::getpid()) + suffix;
  return path;
}

template <class Reader>
int run_one_input(const uint8_t* data, size_t size, const char* suffix, Reader&& reader) {
  const std::string& path = scratch_path(suffix);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    reader(path, std::string(reinterpret_cast<const char*>(data), size));
  } catch (const offsetmesh::InputError&) {
    // expected for bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: reader threw a non-InputError exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}

}  // namespace offsetmesh::fuzz
