// libFuzzer target: IGES import through OpenCASCADE (data_input::import_iges). Any input -> success
// or offsetmesh::InputError. OCCT itself is not instrumented: coverage feedback comes from our code
// around it, so the seeds (fuzz/seeds/iges, data/plate/plate.igs) carry most of the structure.
#include "fuzz/fuzz_input_file.hpp"
#include "tools/data_input/iges_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return offsetmesh::fuzz::run_one_input(data, size, ".igs",
      [](const std::string& path, const std::string&) { offsetmesh::data_input::import_iges(path); });
}
