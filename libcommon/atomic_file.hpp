// Atomic output: content goes to "<path>.tmp.<pid>" and is renamed over <path> only when complete,
// so a failing stage never leaves a half-written file behind.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

namespace offsetmesh {

// Writes via the callback into a temporary file, then renames it to path. On any exception the
// temporary file is removed and the exception propagates. Path "-" writes to stdout. While an
// OutputSet is open (libcommon/output_set.hpp) the rename is deferred to its commit().
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write);
void write_file_atomic(const std::string& path, std::string_view content);

// Reads a whole file; throws InputError naming the file if it cannot be opened.
std::string read_file_text(const std::string& path);

}  // namespace offsetmesh
