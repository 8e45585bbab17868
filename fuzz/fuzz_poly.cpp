// libFuzzer target: poly reader. Any input -> success or offsetmesh::InputError.
#include "fuzz/fuzz_input_file.hpp"
#include "tools/data_input/poly_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return offsetmesh::fuzz::run_one_input(data, size, ".poly",
      [](const std::string& path, const std::string& text) { (void)path; (void)text; offsetmesh::data_input::import_poly(path, text); });
}
