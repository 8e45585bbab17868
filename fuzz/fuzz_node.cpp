// libFuzzer target: the Triangle .node file a .poly file points to when its own vertex section is
// empty (data_input::import_poly). The input is the .node file; beside it, a fixed .poly (no
// vertices, a square with a square hole on vertices 1-8, one hole point). Any input -> success or
// offsetmesh::InputError.
#include <filesystem>

#include "fuzz/fuzz_input_file.hpp"
#include "tools/data_input/poly_import.hpp"

namespace {

constexpr const char* poly_text =
    "0 2 0 1\n"
    "8 1\n"
    "1 1 2 1\n2 2 3 1\n3 3 4 1\n4 4 1 1\n"
    "5 5 6 2\n6 6 7 2\n7 7 8 2\n8 8 5 2\n"
    "1\n1 5 5\n";

// Written once per process, beside the scratch .node file.
const std::string& poly_path(const std::string& node_path) {
  static const std::string path = [&] {
    const std::string p = std::filesystem::path(node_path).replace_extension(".poly").string();
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << poly_text;
    return p;
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return offsetmesh::fuzz::run_one_input(data, size, ".node", [](const std::string& path, const std::string&) {
    offsetmesh::data_input::import_poly(poly_path(path), poly_text);
  });
}
