// How a stage file's large arrays are stored: JSON text, or raw little-endian blocks appended after
// the JSON text (formats/README.md, "Binary encoding"). Readers accept both without being told;
// writers choose by the Encoding they are given.
#pragma once

#include <cstddef>

#include "libcommon/encoding.hpp"  // Encoding, parse_encoding, encoding_environment_variable

namespace offsetmesh {

// The size (entries - points, triangles, edges, values - in the bulk arrays of one file) from which
// `automatic` writes binary: below it (a mesh of up to about 6k triangles), text stays readable by
// any JSON tool at little cost; above it, reading and writing text is a tenth of an adaptive
// iteration's time (docs/decisions.md#binary-threshold).
inline constexpr std::size_t binary_threshold_entries = 20000;

// Encoding::from_environment resolved: the variable's value, or automatic when it is unset or empty.
Encoding resolve_encoding(Encoding requested);

// Whether a file whose bulk arrays hold `entries` entries is written binary under `requested`.
bool writes_binary(Encoding requested, std::size_t entries);

}  // namespace offsetmesh
