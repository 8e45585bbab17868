// libFuzzer target: IGES import through OpenCASCADE (data_input::import_iges). Any input -> success
// or offsetmesh::InputError. OCCT itself is not instrumented: coverage feedback comes from our code
// around it, so the seeds (fuzz/seeds/iges, data/plate/plate.igs) carry most of the structure.
//
// OCCT's IGES controller fills static tables on first use (IGESControl_Controller::Init ->
// Interface_Static::Init -> MoniTool_TypedValue::AddEnum) and never frees them: LeakSanitizer
// reports that memory against whichever input ran first. It is done once here, before fuzzing,
// with leak tracking off, so that a leak reported later is one per input.
#include <sanitizer/lsan_interface.h>

#include <fstream>

#include "fuzz/fuzz_input_file.hpp"
#include "tools/data_input/iges_import.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  __lsan_disable();
  const std::string& path = offsetmesh::fuzz::scratch_path(".igs");
  std::ofstream(path, std::ios::binary | std::ios::trunc) << "not IGES\n";
  try {
    offsetmesh::data_input::import_iges(path);
  } catch (const std::exception&) {
  }
  __lsan_enable();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return offsetmesh::fuzz::run_one_input(data, size, ".igs",
      [](const std::string& path, const std::string&) { offsetmesh::data_input::import_iges(path); });
}
