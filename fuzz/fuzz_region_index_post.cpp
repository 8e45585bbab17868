// libFuzzer target: region_index_post reader. Any input -> success or offsetmesh::InputError.
#include "fuzz/fuzz_input_file.hpp"
#include "tools/post_process/region_index.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return offsetmesh::fuzz::run_one_input(data, size, ".json",
      [](const std::string& path, const std::string& text) { (void)path; (void)text; offsetmesh::post_process::read_region_index(path); });
}
