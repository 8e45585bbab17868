// System file reader and writer. Layout and constraints: formats/system.md.
#include "formats/system_file.hpp"

#include <charconv>
#include <cmath>
#include <map>

#include "formats/json_io.hpp"
#include "formats/physics_json.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/expression.hpp"

namespace offsetmesh {

namespace {

using namespace format_io;

// A conductivity tensor is symmetric when |kxy - kyx| <= this * max |k_ij|.
constexpr double conductivity_symmetry_tolerance = 1e-12;

// Compiles `expr` (libcommon/expression.hpp: variables x, y, t); throws naming `where` otherwise.
void check_expression(const std::string& file, const std::string& where, const std::string& expr) {
  (void)Expression(expr, file + ": " + where);
}

void check_scalar(const std::string& file, const std::string& where, const ScalarExpr& s) {
  if (s.is_constant) {
    if (!std::isfinite(s.constant)) fail(file, where, "value is not finite");
    // A constant's text is its decimal value; an expression marked constant would be written as
    // the number and lose the expression, so it is a mistake of the producer.
    double parsed = 0;
    const char* end = s.expr.data() + s.expr.size();
    const auto r = std::from_chars(s.expr.data(), end, parsed);
    if (!s.expr.empty() && (r.ec != std::errc() || r.ptr != end))
      fail(file, where, "\"" + s.expr + "\" is marked constant (is_constant) but is an expression; set is_constant = false");
  } else {
    check_expression(file, where, s.expr);
  }
}

ScalarExpr read_scalar(const JsonCursor& c) {
  ScalarExpr s;
  if (c.value().is_string()) {
    s.expr = c.string();
    s.is_constant = false;
    s.constant = 0;
  } else if (c.value().is_number()) {
    s.constant = c.number();
    s.expr = double_text(s.constant);
    s.is_constant = true;
  } else {
    c.fail("expected a number or an expression string of x, y, t");
  }
  return s;
}

Json scalar_json(const ScalarExpr& s) { return s.is_constant ? Json(s.constant) : Json(s.expr); }

const char* source_name(SourceType t) {
  switch (t) {
    case SourceType::area: return "area";
    case SourceType::disc: return "disc";
    case SourceType::point: return "point";
  }
  return "?";
}

std::string material_where(const MaterialProps& m, std::size_t i) {
  return item("materials", i) + " (material \"" + m.name + "\")";
}

void validate_system(const SystemFile& s, const std::string& file) {
  if (s.physics_resolution < 0)
    fail(file, "physics_resolution", "must be >= 0 (0: no physics), got " + std::to_string(s.physics_resolution));
  if (s.materials.empty()) fail(file, "materials", "at least one material is needed");
  std::set<int> material_ids;
  std::set<std::string> material_names;
  for (std::size_t i = 0; i < s.materials.size(); ++i) {
    const MaterialProps& m = s.materials[i];
    const std::string where = material_where(m, i);
    if (!material_ids.insert(m.id).second) fail(file, where + ".id", "material id " + std::to_string(m.id) + " appears twice");
    if (m.name.empty()) fail(file, where + ".name", "a material needs a name");
    if (!material_names.insert(m.name).second) fail(file, where + ".name", "material name appears twice");
    if (!std::isfinite(m.c) || m.c < 0) fail(file, where + ".c", "heat capacity " + double_text(m.c) + " must be >= 0");
    if (s.time.transient && !(m.c > 0))
      fail(file, where + ".c", "a transient problem needs heat capacity > 0, got " + double_text(m.c));
    for (double v : m.k)
      if (!std::isfinite(v)) fail(file, where + ".k", "conductivity is not finite");
    const bool scalar = m.k[1] == 0 && m.k[2] == 0 && m.k[0] == m.k[3];
    if (scalar && !(m.k[0] > 0))
      fail(file, where + ".k", "conductivity " + double_text(m.k[0]) + " must be > 0");
    if (!scalar) {
      const double scale = std::fmax(std::fmax(std::fabs(m.k[0]), std::fabs(m.k[1])), std::fmax(std::fabs(m.k[2]), std::fabs(m.k[3])));
      if (std::fabs(m.k[1] - m.k[2]) > conductivity_symmetry_tolerance * scale)
        fail(file, where + ".k", "conductivity tensor must be symmetric (kxy " + double_text(m.k[1]) + " != kyx " + double_text(m.k[2]) + ")");
      const double det = m.k[0] * m.k[3] - m.k[1] * m.k[2];
      if (!(m.k[0] > 0) || !(det > 0))
        fail(file, where + ".k", "conductivity tensor must be positive definite (kxx " + double_text(m.k[0]) +
                                     ", determinant " + double_text(det) + ")");
    }
    if (!std::isfinite(m.omega) || m.omega < 0) fail(file, where + ".omega", "perfusion " + double_text(m.omega) + " must be >= 0");
    if (!std::isfinite(m.Ta)) fail(file, where + ".Ta", "value is not finite");
  }
  const std::set<int> group_ids = check_groups(file, "groups", s.groups);
  std::set<int> bc_groups;
  for (std::size_t i = 0; i < s.boundary_conditions.size(); ++i) {
    const BoundaryCondition& bc = s.boundary_conditions[i];
    const std::string where = item("boundary_conditions", i);
    if (!group_ids.count(bc.group))
      fail(file, where + ".group", "boundary group " + std::to_string(bc.group) + " is not listed in \"groups\"");
    for (const BoundaryGroup& g : s.groups)
      if (g.id == bc.group && !g.name.empty() && !bc.group_name.empty() && g.name != bc.group_name)
        fail(file, where + ".group_name", "'" + bc.group_name + "', but group " + std::to_string(bc.group) + " is '" +
                                              g.name + "' in \"groups\"");
    if (!bc_groups.insert(bc.group).second)
      fail(file, where + ".group", "boundary group " + std::to_string(bc.group) + " has a second boundary condition");
    if (bc.type == BcType::robin) {
      check_scalar(file, where + ".h", bc.h);
      check_scalar(file, where + ".Tamb", bc.Tamb);
    } else {
      check_scalar(file, where + ".value", bc.value);
    }
  }
  for (std::size_t i = 0; i < s.sources.size(); ++i) {
    const Source& src = s.sources[i];
    const std::string where = item("sources", i);
    check_scalar(file, where + ".strength", src.strength);
    if (src.type == SourceType::area && !src.material.empty() && !material_names.count(src.material))
      fail(file, where + ".material", "material \"" + src.material + "\" is not listed in \"materials\"");
    if (src.type != SourceType::area && (!std::isfinite(src.center.x) || !std::isfinite(src.center.y)))
      fail(file, where + ".center", "coordinate is not finite");
    if (src.type == SourceType::disc && (!(src.radius > 0) || !std::isfinite(src.radius)))
      fail(file, where + ".radius", "disc radius " + double_text(src.radius) + " must be > 0");
  }
  const TimeSettings& t = s.time;
  if (!(t.theta >= 0 && t.theta <= 1)) fail(file, "time.theta", "theta " + double_text(t.theta) + " must lie in [0, 1]");
  if (t.dt && !(*t.dt > 0 && std::isfinite(*t.dt))) fail(file, "time.dt", "time step " + double_text(*t.dt) + " must be > 0");
  if (t.fourier && !(*t.fourier > 0 && std::isfinite(*t.fourier)))
    fail(file, "time.fourier", "Fourier number " + double_text(*t.fourier) + " must be > 0");
  if (t.steps && *t.steps <= 0) fail(file, "time.steps", "number of steps must be > 0, got " + std::to_string(*t.steps));
  if (t.end_time && !(*t.end_time > 0 && std::isfinite(*t.end_time)))
    fail(file, "time.end_time", "end time " + double_text(*t.end_time) + " must be > 0");
  if (t.output_every < 1) fail(file, "time.output_every", "must be >= 1, got " + std::to_string(t.output_every));
  if (t.transient && t.dt.has_value() == t.fourier.has_value())
    fail(file, "time", "a transient problem needs exactly one of \"dt\" and \"fourier\"");
  if (t.transient && !t.steps && !t.end_time) fail(file, "time", "a transient problem needs \"steps\" or \"end_time\"");
  check_scalar(file, "time.initial", t.initial);
  if (s.exact) check_expression(file, "exact", *s.exact);
}

void read_k(const JsonCursor& c, const std::string& material_where_text, double k[4]) {
  const Json& v = c.value();
  if (v.is_number()) {
    const double x = c.number();
    k[0] = x; k[1] = 0; k[2] = 0; k[3] = x;
    return;
  }
  if (!v.is_array() || v.size() != 2 || !v[0].is_array() || v[0].size() != 2 || !v[1].is_array() || v[1].size() != 2)
    throw InputError(material_where_text + ".k: expected a number or a 2x2 array [[kxx, kxy], [kyx, kyy]]");
  k[0] = c.at(0).at(0).number();
  k[1] = c.at(0).at(1).number();
  k[2] = c.at(1).at(0).number();
  k[3] = c.at(1).at(1).number();
}

}  // namespace

const char* bc_type_name(BcType t) {
  switch (t) {
    case BcType::dirichlet: return "dirichlet";
    case BcType::neumann: return "neumann";
    case BcType::robin: return "robin";
  }
  return "?";
}

SystemFile read_system_file(const std::string& path) {
  return read_stage_file(path, "system", [&](const JsonCursor& root) {
    SystemFile s;
    if (root.has("physics_resolution")) s.physics_resolution = read_int(root.at("physics_resolution"));
    {
      const JsonCursor mats = root.at("materials");
      s.materials.resize(mats.size());
      for (std::size_t i = 0; i < s.materials.size(); ++i) {
        const JsonCursor c = mats.at(i);
        MaterialProps& m = s.materials[i];
        m.id = read_int(c.at("id"));
        m.name = c.at("name").string();
        m.c = c.number_or("c", 1.0);
        if (c.has("k")) read_k(c.at("k"), path + ": " + material_where(m, i), m.k);
        m.omega = c.number_or("omega", 0.0);
        m.Ta = c.number_or("Ta", 0.0);
      }
    }
    if (root.has("groups")) s.groups = read_groups(root.at("groups"));
    if (root.has("boundary_conditions")) {
      const JsonCursor bcs = root.at("boundary_conditions");
      s.boundary_conditions.resize(bcs.size());
      for (std::size_t i = 0; i < s.boundary_conditions.size(); ++i) {
        const JsonCursor c = bcs.at(i);
        BoundaryCondition& bc = s.boundary_conditions[i];
        bc.group = read_int(c.at("group"));
        bc.group_name = c.string_or("group_name", "");
        physics_json::read_bc_values(c, "boundary condition", read_scalar, bc);
      }
    }
    if (root.has("sources")) {
      const JsonCursor srcs = root.at("sources");
      s.sources.resize(srcs.size());
      for (std::size_t i = 0; i < s.sources.size(); ++i) {
        const JsonCursor c = srcs.at(i);
        Source& src = s.sources[i];
        src.name = c.string_or("name", "");
        physics_json::read_source_values(c, "source", read_scalar, src);
      }
    }
    if (root.has("time")) {
      const JsonCursor c = root.at("time");
      if (!c.value().is_object()) c.fail("expected an object");
      // The old spelling of "mode" would otherwise read as a steady problem.
      if (c.has("transient"))
        c.at("transient").fail("write \"mode\": \"transient\" or \"steady\" (the system file spells the time "
                               "settings as the problem file does); rerun data_input");
      s.time = physics_json::read_time(c, read_scalar);
    }
    if (root.has("exact")) s.exact = root.at("exact").string();
    validate_system(s, path);
    return s;
  });
}

void write_system_file(const std::string& path, const SystemFile& system) {
  validate_system(system, path + ": not written");
  Json doc = Json::object();
  Json mats = Json::array();
  for (const MaterialProps& m : system.materials) {
    Json j = {{"id", m.id}, {"name", m.name}, {"c", m.c}};
    if (m.k[1] == 0 && m.k[2] == 0 && m.k[0] == m.k[3]) j["k"] = m.k[0];
    else j["k"] = Json::array({Json::array({m.k[0], m.k[1]}), Json::array({m.k[2], m.k[3]})});
    j["omega"] = m.omega;
    j["Ta"] = m.Ta;
    mats.push_back(std::move(j));
  }
  doc["materials"] = std::move(mats);
  doc["groups"] = groups_json(system.groups);
  Json bcs = Json::array();
  for (const BoundaryCondition& bc : system.boundary_conditions) {
    Json j = {{"group", bc.group}, {"group_name", bc.group_name}, {"type", bc_type_name(bc.type)}};
    if (bc.type == BcType::robin) {
      j["h"] = scalar_json(bc.h);
      j["Tamb"] = scalar_json(bc.Tamb);
    } else {
      j["value"] = scalar_json(bc.value);
    }
    bcs.push_back(std::move(j));
  }
  doc["boundary_conditions"] = std::move(bcs);
  Json srcs = Json::array();
  for (const Source& src : system.sources) {
    Json j = {{"type", source_name(src.type)}, {"name", src.name}, {"strength", scalar_json(src.strength)}};
    if (src.type == SourceType::area) j["material"] = src.material;
    if (src.type != SourceType::area) j["center"] = {src.center.x, src.center.y};
    if (src.type == SourceType::disc) j["radius"] = src.radius;
    srcs.push_back(std::move(j));
  }
  doc["sources"] = std::move(srcs);
  Json time = physics_json::time_json(system.time, scalar_json);
  doc["time"] = std::move(time);
  if (system.exact) doc["exact"] = *system.exact;
  // A small file: each section through nlohmann (shortest exact doubles), in the spec's order.
  write_file_atomic(path, [&](std::ostream& out) {
    JsonWriter w(out);
    w.header("system");
    w.key("physics_resolution"); w.integer(system.physics_resolution);
    for (const char* key : {"materials", "groups", "boundary_conditions", "sources", "time", "exact"}) {
      if (!doc.contains(key)) continue;
      w.key(key);
      w.pretty(doc[key]);
    }
    w.finish();
  });
}

}  // namespace offsetmesh
