#include "tools/fem2d/heat_model.hpp"

#include <cmath>
#include <map>
#include <optional>

#include "formats/name_check.hpp"
#include "libcommon/number_text.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "libcommon/size_field.hpp"

namespace offsetmesh::fem2d {

Expression field_expression(const ScalarExpr& value, const std::string& where) {
  if (value.is_constant) {
    if (!std::isfinite(value.constant)) throw InputError(where + ": value is not a finite number");
    return Expression(value.constant);
  }
  return Expression(value.expr, where);
}

namespace {

// Triangles whose area is below this fraction of (largest extent)^2 count as degenerate.
constexpr double degenerate_area_fraction = 1e-20;
// Conductivity tensors with |k01 - k10| above this fraction of |k| are rejected as not symmetric.
constexpr double tensor_symmetry_tolerance = 1e-12;

void check_grid(const Grid& grid, const std::string& path, std::vector<double>& area) {
  const std::size_t n = grid.nodes.size();
  require(n >= 3, path + ": the grid has " + std::to_string(n) + " nodes; a mesh needs at least 3");
  require(!grid.triangles.empty(), path + ": the grid has no triangles");
  // The per-node and per-triangle checks build their message only on failure (a message built
  // for every one of a million triangles cost more than the assembly).
  for (std::size_t i = 0; i < n; ++i)
    if (!(std::isfinite(grid.nodes[i].x) && std::isfinite(grid.nodes[i].y)))
      throw InputError(path + ": node " + std::to_string(i) + " has a coordinate that is not a finite number");
  require(grid.triangle_material.size() == grid.triangles.size(),
          path + ": " + std::to_string(grid.triangle_material.size()) + " triangle materials for " +
              std::to_string(grid.triangles.size()) + " triangles");
  const double extent = bounding_box(grid.nodes).largest_extent();
  const double min_area = degenerate_area_fraction * extent * extent;
  area.resize(grid.triangles.size());
  for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
    const Triangle& t = grid.triangles[e];
    for (int v : t)
      if (!(v >= 0 && static_cast<std::size_t>(v) < n))
        throw InputError(path + ": triangle " + std::to_string(e) + " refers to node " + std::to_string(v) +
                         ", which does not exist (" + std::to_string(n) + " nodes)");
    const double a2 = orient2d(grid.nodes[t[0]], grid.nodes[t[1]], grid.nodes[t[2]]);
    if (!(a2 > 2 * min_area))
      throw InputError(path + ": triangle " + std::to_string(e) + " (nodes " + std::to_string(t[0]) + ", " +
                       std::to_string(t[1]) + ", " + std::to_string(t[2]) + ") is " +
                       (a2 < 0 ? "inverted (clockwise)" : "degenerate (zero area)") +
                       "; triangles must be counter-clockwise with positive area");
    area[e] = 0.5 * a2;
  }
  for (std::size_t i = 0; i < grid.boundary_edges.size(); ++i) {
    const GroupedEdge& g = grid.boundary_edges[i];
    if (!(g.a >= 0 && g.b >= 0 && static_cast<std::size_t>(g.a) < n && static_cast<std::size_t>(g.b) < n && g.a != g.b))
      throw InputError(path + ": boundary edge " + std::to_string(i) + " refers to nodes that do not exist");
  }
}

MaterialModel check_material(const MaterialProps& p, const std::string& path, bool steady) {
  const std::string what = path + ": material " + std::to_string(p.id) + (p.name.empty() ? "" : " ('" + p.name + "')");
  MaterialModel m;
  m.id = p.id;
  m.name = p.name;
  for (double v : {p.c, p.k[0], p.k[1], p.k[2], p.k[3], p.omega, p.Ta})
    require(std::isfinite(v), what + ": a property is not a finite number");
  const double scale = std::fabs(p.k[0]) + std::fabs(p.k[3]) + std::fabs(p.k[1]) + std::fabs(p.k[2]);
  require(std::fabs(p.k[1] - p.k[2]) <= tensor_symmetry_tolerance * scale,
          what + ": conductivity tensor k = [" + number_text(p.k[0], 10) + " " + number_text(p.k[1], 10) + "; " + number_text(p.k[2], 10) + " " +
              number_text(p.k[3], 10) + "] is not symmetric");
  const double det = p.k[0] * p.k[3] - p.k[1] * p.k[2];
  require(p.k[0] > 0 && det > 0, what + ": conductivity k must be > 0 (positive definite for a tensor), got k = [" +
                                     number_text(p.k[0], 10) + " " + number_text(p.k[1], 10) + "; " + number_text(p.k[2], 10) + " " + number_text(p.k[3], 10) + "]");
  require(p.omega >= 0, what + ": perfusion omega must be >= 0, got " + number_text(p.omega, 10));
  require(steady || p.c > 0, what + ": heat capacity c must be > 0 for a transient run, got " + number_text(p.c, 10));
  m.c = p.c;
  for (int i = 0; i < 4; ++i) m.k[i] = p.k[i];
  m.omega = p.omega;
  m.Ta = p.Ta;
  return m;
}

// Step 0: the grid and the system must number materials and groups alike (the steps below join
// them by id).
void check_numbering_agrees(const Grid& grid, const SystemFile& system, const ModelOptions& options) {
  const std::string& gpath = options.grid_path;
  const std::string& spath = options.system_path;
  const std::string remedy = "the grid and the system file come from different data_input runs; pass the "
                             "system.json written with the grid's geometry, or remake the grid (pre_process --system " +
                             spath + ", mesh2d, post_process)";
  std::vector<NamedId> system_materials, condition_groups;
  for (const MaterialProps& p : system.materials) system_materials.push_back({p.id, p.name});
  for (const BoundaryCondition& bc : system.boundary_conditions) condition_groups.push_back({bc.group, bc.group_name});
  check_names_agree("material", gpath, named_ids(grid.materials), spath, system_materials, remedy);
  check_names_agree("boundary group", gpath, named_ids(grid.groups), spath, named_ids(system.groups), remedy);
  check_names_agree("boundary group", gpath, named_ids(grid.groups), spath, condition_groups, remedy);
}

// Step 1: the materials, and each triangle's; every material a triangle uses needs properties in
// the system file (by id). Returns the index in model.materials of each material id.
std::map<int, int> add_materials(const Grid& grid, const SystemFile& system, const ModelOptions& options, HeatModel& model) {
  const std::string& spath = options.system_path;
  std::map<int, int> index_of_id;
  for (const MaterialProps& p : system.materials) {
    require(!index_of_id.count(p.id), spath + ": material " + std::to_string(p.id) + " is defined twice");
    index_of_id[p.id] = static_cast<int>(model.materials.size());
    model.materials.push_back(check_material(p, spath, options.steady));
  }
  model.triangle_material.resize(grid.triangles.size());
  for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
    const int id = grid.triangle_material[e];
    auto it = index_of_id.find(id);
    if (it == index_of_id.end()) {
      std::string name;
      for (const MaterialRef& r : grid.materials)
        if (r.id == id) name = r.name;
      throw InputError(spath + ": material " + std::to_string(id) + (name.empty() ? "" : " ('" + name + "')") +
                       ", used by triangle " + std::to_string(e) + " of " + options.grid_path +
                       ", has no properties; add it to the system's materials with k (and c, omega, Ta)");
    }
    model.triangle_material[e] = it->second;
  }
  return index_of_id;
}

// The condition of one boundary group, its expressions compiled.
BoundaryModel boundary_model(int group, const std::string& name, const BoundaryCondition& bc, const std::string& spath,
                             HeatModel& model) {
  BoundaryModel b;
  b.group = group;
  b.name = name.empty() ? bc.group_name : name;
  b.type = bc.type;
  const std::string where = spath + ": boundary group " + std::to_string(group);
  if (bc.type == BcType::robin) {
    b.h = field_expression(bc.h, where + ": h");
    b.Tamb = field_expression(bc.Tamb, where + ": Tamb");
    if (b.h.is_constant()) require(b.h.constant() >= 0, where + ": Robin coefficient h must be >= 0");
    model.time_dependent_operator |= b.h.depends_on_time();
  } else {
    b.value = field_expression(bc.value, where + (bc.type == BcType::dirichlet ? ": T0" : ": q0"));
  }
  model.has_dirichlet |= bc.type == BcType::dirichlet;
  return b;
}

// Step 2: one boundary condition per boundary group that has edges on the grid (group 0 is the
// interface). Returns the groups without a condition (insulated), as the warning names them.
std::string add_boundary_conditions(const Grid& grid, const SystemFile& system, const ModelOptions& options,
                                    HeatModel& model) {
  const std::string& gpath = options.grid_path;
  const std::string& spath = options.system_path;
  std::map<int, const BoundaryCondition*> bc_of_group;
  for (const BoundaryCondition& bc : system.boundary_conditions) {
    require(!bc_of_group.count(bc.group),
            spath + ": boundary group " + std::to_string(bc.group) + " has two boundary conditions");
    bc_of_group[bc.group] = &bc;
  }
  std::map<int, std::vector<int>> edges_of_group;
  std::string insulated;  // the groups without a condition, for the warning
  for (std::size_t i = 0; i < grid.boundary_edges.size(); ++i)
    if (grid.boundary_edges[i].group > 0) edges_of_group[grid.boundary_edges[i].group].push_back(static_cast<int>(i));
  for (auto& [group, edges] : edges_of_group) {
    std::string name;
    for (const BoundaryGroup& g : grid.groups)
      if (g.id == group) name = g.name;
    auto it = bc_of_group.find(group);
    if (it == bc_of_group.end()) {  // insulated: zero flux adds nothing to the system
      insulated += (insulated.empty() ? "" : ", ") + std::to_string(group) + (name.empty() ? "" : " ('" + name + "')");
      continue;
    }
    BoundaryModel b = boundary_model(group, name, *it->second, spath, model);
    b.edges = std::move(edges);
    model.boundaries.push_back(std::move(b));
  }
  if (!insulated.empty())
    log_warning(spath + ": boundary group(s) " + insulated + " of " + gpath +
                " have no boundary condition and are insulated (zero flux)");
  for (const auto& [group, bc] : bc_of_group)
    if (!edges_of_group.count(group))
      log_warning(spath + ": boundary group " + std::to_string(group) + " has a condition but no edges on " + gpath);
  return insulated;
}

// Step 3: the sources; an area source limited to a material names it by name or id.
void add_sources(const Grid& grid, const SystemFile& system, const std::string& spath,
                 const std::map<int, int>& index_of_id, HeatModel& model) {
  std::optional<TriangleLocator> locator;  // built for the first point source
  for (std::size_t i = 0; i < system.sources.size(); ++i) {
    const Source& s = system.sources[i];
    const std::string where = spath + ": source " + std::to_string(i) + (s.name.empty() ? "" : " ('" + s.name + "')");
    SourceModel m;
    m.type = s.type;
    m.name = s.name;
    m.strength = field_expression(s.strength, where + ": strength");
    m.center = s.center;
    m.radius = s.radius;
    if (s.type == SourceType::area && !s.material.empty()) {
      for (std::size_t k = 0; k < model.materials.size(); ++k)
        if (model.materials[k].name == s.material || std::to_string(model.materials[k].id) == s.material)
          m.material_index = static_cast<int>(k);
      for (const MaterialRef& r : grid.materials)
        if (m.material_index < 0 && r.name == s.material && index_of_id.count(r.id)) m.material_index = index_of_id.at(r.id);
      require(m.material_index >= 0, where + ": material '" + s.material + "' is not a material of the system");
    }
    if (s.type != SourceType::area)
      require(std::isfinite(s.center.x) && std::isfinite(s.center.y), where + ": centre is not a finite point");
    if (s.type == SourceType::disc)
      require(std::isfinite(s.radius) && s.radius > 0, where + ": disc radius must be > 0");
    if (s.type == SourceType::point && !grid.triangles.empty()) {
      if (!locator) locator.emplace(grid.nodes, grid.triangles);
      const FieldLocation at = locator->locate(s.center);
      if (at.inside()) {  // outside: assembling the source says so
        m.point_triangle = at.triangle;
        m.point_weight = at.weight;
      }
    }
    model.sources.push_back(std::move(m));
  }
}

// Step 4: a steady problem without Dirichlet, Robin or perfusion fixes T only up to a constant.
void check_steady_problem_is_posed(const HeatModel& model, const ModelOptions& options, const std::string& insulated) {
  if (!options.steady || model.has_dirichlet) return;
  bool anchored = false;
  for (const BoundaryModel& b : model.boundaries) anchored |= b.type == BcType::robin;
  for (const MaterialModel& m : model.materials) anchored |= m.omega > 0;
  require(anchored, options.system_path + ": the steady problem has no Dirichlet or Robin condition" +
                        (insulated.empty() ? std::string() : " (groups without one are insulated: " + insulated + ")") +
                        " and no perfusion, so the temperature is fixed only up to a constant; give one boundary "
                        "group a Dirichlet or Robin condition");
}

}  // namespace

HeatModel build_heat_model(const Grid& grid, const SystemFile& system, const ModelOptions& options) {
  HeatModel model;
  model.grid = &grid;
  model.source_scale = options.source_scale;
  require(std::isfinite(options.source_scale), "--source-scale must be a finite number");
  check_grid(grid, options.grid_path, model.triangle_area);
  check_numbering_agrees(grid, system, options);
  const std::map<int, int> index_of_id = add_materials(grid, system, options, model);
  const std::string insulated = add_boundary_conditions(grid, system, options, model);
  add_sources(grid, system, options.system_path, index_of_id, model);
  check_steady_problem_is_posed(model, options, insulated);
  return model;
}

}  // namespace offsetmesh::fem2d
