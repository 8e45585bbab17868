// libFuzzer target: the shared region index reader (formats/region_index_file.hpp,
// read_region_index_file). Any input -> success or offsetmesh::InputError.
#include "formats/region_index_file.hpp"
#include "fuzz/fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return offsetmesh::fuzz::run_one_input(data, size, ".json",
      [](const std::string& path, const std::string&) { offsetmesh::read_region_index_file(path); });
}
