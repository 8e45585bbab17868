#include "tools/data_input/iges_import.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/data_input/iges_occt.hpp"
#include "tools/data_input/imported_loops.hpp"

namespace offsetmesh::data_input {

namespace {

constexpr const char* module_name = "liboffsetmesh_iges.so";

// Where the OpenCASCADE module may be: $OFFSETMESH_IGES_MODULE, beside the executable or library
// holding this code (the build tree's bin/ holds both), the install prefix's lib/offsetmesh/
// relative to it and absolute, and the build tree's own copy.
std::vector<std::string> module_candidates() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("OFFSETMESH_IGES_MODULE"); env && *env) candidates.push_back(env);
  std::vector<std::filesystem::path> dirs;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&module_candidates), &info) != 0 && info.dli_fname &&
      std::filesystem::path(info.dli_fname).has_parent_path())
    dirs.push_back(std::filesystem::path(info.dli_fname).parent_path());
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path());
  for (const auto& dir : dirs) {
    candidates.push_back((dir / module_name).string());
    candidates.push_back((dir / ".." / OFFSETMESH_IGES_MODULE_LIBDIR / module_name).string());
  }
  candidates.push_back(std::string(OFFSETMESH_IGES_MODULE_INSTALLED));
  candidates.push_back(std::string(OFFSETMESH_IGES_MODULE_BUILT));
  std::vector<std::string> unique;
  for (auto& candidate : candidates)
    if (std::find(unique.begin(), unique.end(), candidate) == unique.end()) unique.push_back(std::move(candidate));
  return unique;
}

IgesReadFunction load_module() {
  static std::once_flag once;
  static IgesReadFunction function = nullptr;
  static std::string failure;
  std::call_once(once, [] {
    std::string tried;
    for (const std::string& candidate : module_candidates()) {
      if (!std::filesystem::exists(candidate)) {
        tried += "\n  " + candidate + ": absent";
        continue;
      }
      // Kept open for the process: the curves' evaluators call into OCCT.
      void* handle = ::dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        tried += "\n  " + candidate + ": " + ::dlerror();
        continue;
      }
      function = reinterpret_cast<IgesReadFunction>(::dlsym(handle, iges_read_symbol));
      if (function) return;
      tried += "\n  " + candidate + ": no symbol " + iges_read_symbol;
    }
    failure = std::string("the IGES import's OpenCASCADE module (") + module_name +
              ") could not be loaded; tried:" + tried + "\nset OFFSETMESH_IGES_MODULE to its path";
  });
  if (!function) throw InputError(failure);
  return function;
}

}  // namespace

LoopImport import_iges(const std::string& path) {
  require(std::filesystem::exists(path), path + ": no such file");
  IgesRead read;
  load_module()(path.c_str(), iges_relative_tolerance, &read);
  if (!read.error.empty()) throw InputError(read.error);
  std::vector<ImportedPiece> pieces;
  pieces.reserve(read.edges.size());
  for (IgesEdge& edge : read.edges) {
    std::shared_ptr<const Curve> curve;
    if (edge.line)
      curve = std::make_shared<LineCurve>(edge.eval(edge.t0), edge.eval(edge.t1));
    else
      curve = std::make_shared<ParametricCurve>(std::move(edge.eval), edge.t0, edge.t1, ParametricCurve::default_samples);
    pieces.push_back({curve, std::move(edge.name), ""});
  }
  log_verbose(path + ": " + std::to_string(pieces.size()) + " IGES edges");
  return loop_import(build_loop_model(path, chain_loops(path, std::move(pieces), read.tolerance), FillRule::evenodd));
}

}  // namespace offsetmesh::data_input
