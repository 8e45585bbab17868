#include "tools/data_input/data_input.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include "libcommon/atomic_file.hpp"
#include "libcommon/coordinate_range.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/data_input/boundary_resampling.hpp"
#include "tools/data_input/contours_import.hpp"
#include "tools/data_input/gmsh_import.hpp"
#include "tools/data_input/iges_import.hpp"
#include "tools/data_input/svg_import.hpp"
#include "tools/data_input/poly_import.hpp"
#include "tools/data_input/problem_reader.hpp"
#include "tools/data_input/shared_edges.hpp"

namespace offsetmesh::data_input {

InputKind detect_input_kind(const std::string& path, const std::string& text) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".poly") return InputKind::poly;
  if (ext == ".igs" || ext == ".iges") return InputKind::iges;
  if (ext == ".svg") return InputKind::svg;
  if (ext == ".msh") return InputKind::gmsh;
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '[') return InputKind::contours;
  if (first != std::string::npos && text[first] == '{') return InputKind::problem;
  throw InputError(path + ": not a problem: expected a Triangle .poly file, a contours JSON array or a problem JSON object");
}

void check_coordinate_range(const BoundaryModel& model, const std::string& input) {
  auto entity_at = [&](std::size_t vertex) {
    for (const Piece& p : model.pieces)
      if ((std::size_t(p.start) == vertex || std::size_t(p.end) == vertex) && std::size_t(p.entity) < model.entities.size())
        return model.entities[std::size_t(p.entity)];  // "rectangle 'sq'"
    return "point " + std::to_string(vertex);
  };
  std::optional<BoundingBox> domain;
  if (!model.vertices.empty() || !model.pieces.empty()) domain = model_bounding_box(model);
  offsetmesh::check_coordinate_range(input, model.vertices, domain, entity_at);
}

DataInputResult run_data_input(const DataInputOptions& options) {
  DataInputResult result;
  BoundaryModel model;
  {
    PhaseTimer timer("read input");
    const std::string text = read_file_text(options.input);
    result.kind = detect_input_kind(options.input, text);
    if (result.kind == InputKind::iges || result.kind == InputKind::svg || result.kind == InputKind::gmsh) {
      auto imported = result.kind == InputKind::iges  ? import_iges(options.input)
                      : result.kind == InputKind::svg ? import_svg(options.input, text)
                                                      : import_gmsh(options.input, text);
      model = std::move(imported.model);
      result.system = std::move(imported.system);
    } else if (result.kind == InputKind::poly) {
      PolyImport imported = import_poly(options.input, text);
      model = std::move(imported.model);
      result.system = std::move(imported.system);
    } else {
      const Json doc = read_json_file(options.input);
      if (result.kind == InputKind::contours) {
        ContoursImport imported = import_contours(options.input, doc);
        model = std::move(imported.model);
        result.system = std::move(imported.system);
      } else {
        ProblemImport imported = read_problem(options.input, doc);
        model = std::move(imported.model);
        result.system = std::move(imported.system);
        result.mesh = std::move(imported.mesh);
      }
    }
  }
  check_coordinate_range(model, options.input);
  if (options.boundary_resolution) {
    if (*options.boundary_resolution <= 0)
      throw UsageError("--boundary-resolution must be a positive integer, not " + std::to_string(*options.boundary_resolution));
    model.boundary_resolution = *options.boundary_resolution;
  }
  if (options.physics_resolution) {
    if (*options.physics_resolution < 0)
      throw UsageError("--physics-resolution must be >= 0, not " + std::to_string(*options.physics_resolution));
    model.physics_resolution = *options.physics_resolution;
  }
  if (options.convex_hull) model.convex_hull = true;
  result.system.physics_resolution = model.physics_resolution;
  merge_shared_edges(model);
  align_tangent_circles(model);
  {
    PhaseTimer timer("discretise boundary");
    DiscretisationOptions discretisation = options.discretisation;
    for (const auto& sample : samples_on_pieces(model, options.density_interior_nodes))
      discretisation.spacing_samples.push_back(sample);
    result.geometry = discretise(model, discretisation, &result.report);
  }
  // The geometry's material table is the system's: one numbering for every later stage.
  for (const MaterialProps& m : result.system.materials) result.geometry.materials.push_back({m.id, m.name});
  log_verbose(std::to_string(result.geometry.points.size()) + " boundary points, " +
              std::to_string(result.geometry.segments.size()) + " segments, h0 " + std::to_string(result.geometry.h0) +
              ", " + std::to_string(result.report.iterations) + " feature-size rounds");
  return result;
}

void write_data_input_outputs(const std::string& dir, const DataInputResult& result) {
  PhaseTimer timer("write outputs");
  if (dir.empty() || dir == "-") throw UsageError("-o names the output folder (it gets geometry.json and system.json), not '" + dir + "'");
  std::filesystem::create_directories(dir);
  // Failure safety: each file is atomic, and the set is too: when one write fails, all of the
  // stage's outputs go, so geometry.json and system.json never come from different runs.
  const std::vector<std::string> outputs{dir + "/geometry.json", dir + "/system.json", dir + "/mesh.json"};
  try {
    write_geometry_file(outputs[0], result.geometry);
    write_system_file(outputs[1], result.system);
    std::error_code ec;
    if (result.mesh) write_file_atomic(outputs[2], result.mesh->dump(2) + "\n");
    else std::filesystem::remove(outputs[2], ec);  // an earlier run's parameters do not apply
  } catch (...) {
    std::error_code ec;
    for (const std::string& p : outputs) std::filesystem::remove(p, ec);
    throw;
  }
}

}  // namespace offsetmesh::data_input
