// libFuzzer target: Gmsh 1D mesh import, MSH 2.2 and 4.1 ASCII (data_input::import_gmsh). Any input
// -> success or offsetmesh::InputError.
#include "fuzz/fuzz_input_file.hpp"
#include "tools/data_input/gmsh_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return offsetmesh::fuzz::run_one_input(data, size, ".msh",
      [](const std::string& path, const std::string& text) { offsetmesh::data_input::import_gmsh(path, text); });
}
