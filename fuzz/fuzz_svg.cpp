// libFuzzer target: SVG path import (data_input::import_svg). Any input -> success or
// offsetmesh::InputError.
#include "fuzz/fuzz_input_file.hpp"
#include "tools/data_input/svg_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return offsetmesh::fuzz::run_one_input(data, size, ".svg",
      [](const std::string& path, const std::string& text) { offsetmesh::data_input::import_svg(path, text); });
}
