#include "tools/data_input/problem_reader.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "libcommon/error.hpp"
#include "libcommon/expression.hpp"
#include "libcommon/number_text.hpp"
#include "tools/data_input/bspline.hpp"

namespace offsetmesh::data_input {

namespace {

Vec2 read_xy(const JsonCursor& c) {
  if (!c.value().is_array() || c.size() != 2) c.fail("expected a point [x, y]");
  return {c.at(std::size_t(0)).number(), c.at(std::size_t(1)).number()};
}

std::vector<Vec2> read_xy_list(const JsonCursor& c) {
  std::vector<Vec2> points;
  for (std::size_t i = 0; i < c.size(); ++i) points.push_back(read_xy(c.at(i)));
  return points;
}

const std::set<std::string> entity_types{"rectangle", "circle", "polyline", "arc", "bspline"};

// One problem entity before its corners are merged with the others'.
struct EntityShape {
  std::string name, type, label;          // label: "circle 'rim'"
  std::vector<Vec2> corners;              // piece ends in order; closed: corners.size() == curves.size()
  std::vector<std::shared_ptr<const Curve>> curves;
  bool closed = false;
  std::vector<int> corner_vertex;         // after merging
  std::vector<int> pieces;                // indices into BoundaryModel::pieces
  int start() const { return corner_vertex.front(); }
  int end() const { return closed ? corner_vertex.front() : corner_vertex.back(); }
};

EntityShape read_entity(const JsonCursor& e) {
  EntityShape s;
  s.name = e.at("name").string();
  s.type = e.at("type").string();
  s.label = s.type + " '" + s.name + "'";
  auto fail = [&](const std::string& message) { e.fail(s.label + ": " + message); };
  if (!entity_types.count(s.type))
    e.at("type").fail("entity '" + s.name + "' has unknown type '" + s.type +
                      "' (known: rectangle, circle, polyline, arc, bspline)");
  if (s.type == "rectangle") {
    Vec2 lo, hi;
    if (e.has("min")) {
      lo = read_xy(e.at("min"));
      hi = read_xy(e.at("max"));
    } else {
      const Vec2 c = read_xy(e.at("center"));
      const double w = e.at("width").number(), h = e.at("height").number();
      lo = {c.x - 0.5 * w, c.y - 0.5 * h};
      hi = {c.x + 0.5 * w, c.y + 0.5 * h};
    }
    if (!(hi.x > lo.x) || !(hi.y > lo.y))
      fail("zero or negative width or height: min " + point_text(lo) + ", max " + point_text(hi));
    s.corners = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
    s.closed = true;
  } else if (s.type == "circle") {
    const Vec2 c = read_xy(e.at("center"));
    const double r = e.at("radius").number();
    if (!(r > 0)) fail("radius " + number_text(r) + " must be > 0");
    const double start = e.number_or("start_deg", 0.0) * M_PI / 180;
    auto arc = std::make_shared<ArcCurve>(c, r, start, 2 * M_PI);
    s.corners = {arc->point_at(0)};
    s.curves = {arc};
    s.closed = true;
  } else if (s.type == "polyline") {
    s.corners = read_xy_list(e.at("points"));
    s.closed = e.has("closed") && e.at("closed").boolean();
    // A repeated first point at the end closes the polyline.
    if (s.corners.size() > 2 && s.corners.back() == s.corners.front()) {
      s.corners.pop_back();
      s.closed = true;
    }
    if (s.corners.size() < 2) fail("a polyline needs at least 2 points");
    if (s.closed && s.corners.size() < 3) fail("a closed polyline needs at least 3 points");
    const std::size_t n = s.corners.size();
    for (std::size_t i = 0; i + 1 < n + (s.closed ? 1 : 0); ++i) {
      const Vec2 a = s.corners[i], b = s.corners[(i + 1) % n];
      if (a == b) fail("zero-length segment " + std::to_string(i) + " at " + point_text(a));
    }
    std::map<std::pair<double, double>, std::size_t> seen;
    for (std::size_t i = 0; i < n; ++i) {
      const auto [it, inserted] = seen.try_emplace({s.corners[i].x, s.corners[i].y}, i);
      if (!inserted)
        fail("duplicate point " + point_text(s.corners[i]) + ": points " + std::to_string(it->second) + " and " +
             std::to_string(i) + " coincide");
    }
  } else if (s.type == "arc") {
    std::shared_ptr<ArcCurve> arc;
    if (e.has("points")) {
      const std::vector<Vec2> p = read_xy_list(e.at("points"));
      if (p.size() != 3) fail("an arc by points needs exactly 3 points [start, through, end]");
      const double turn = orient2d(p[0], p[1], p[2]);
      if (p[0] == p[2] || std::fabs(turn) <= 1e-14 * dot(p[2] - p[0], p[2] - p[0]))
        fail("the three points " + point_text(p[0]) + ", " + point_text(p[1]) + ", " + point_text(p[2]) +
             " are collinear or repeated; they do not define an arc");
      // Circumcentre of the three points.
      const Vec2 b = p[1] - p[0], c = p[2] - p[0];
      const double d = 2 * cross(b, c);
      const Vec2 center = p[0] + Vec2{(c.y * dot(b, b) - b.y * dot(c, c)) / d, (b.x * dot(c, c) - c.x * dot(b, b)) / d};
      const double r = distance(center, p[0]);
      const double a0 = std::atan2(p[0].y - center.y, p[0].x - center.x);
      const double a1 = std::atan2(p[2].y - center.y, p[2].x - center.x);
      double sweep = a1 - a0;
      if (turn > 0) { while (sweep <= 0) sweep += 2 * M_PI; }
      else { while (sweep >= 0) sweep -= 2 * M_PI; }
      arc = std::make_shared<ArcCurve>(center, r, a0, sweep);
      s.corners = {p[0], p[2]};
    } else {
      const Vec2 c = read_xy(e.at("center"));
      const double r = e.at("radius").number();
      if (!(r > 0)) fail("radius " + number_text(r) + " must be > 0");
      const double a0 = e.at("start_deg").number(), a1 = e.at("end_deg").number();
      const double sweep = a1 - a0;
      if (sweep == 0 || std::fabs(sweep) > 360)
        fail("sweep end_deg - start_deg = " + number_text(sweep) + " must be nonzero and at most 360 in size");
      if (std::fabs(sweep) == 360) fail("a full turn is a circle; use type \"circle\"");
      arc = std::make_shared<ArcCurve>(c, r, a0 * M_PI / 180, sweep * M_PI / 180);
      s.corners = {arc->point_at(0), arc->point_at(arc->length())};
    }
    s.curves = {arc};
  } else if (s.type == "bspline") {
    const int degree = e.has("degree") ? int(e.at("degree").integer_in(INT_MIN, INT_MAX)) : 3;
    if (degree < 1 || degree > max_bspline_degree)
      e.at("degree").fail(s.label + ": degree " + std::to_string(degree) + " is not supported (1, 2 or 3)");
    if (e.has("knots") || e.has("weights"))
      fail("custom knots and weights are not supported: the spline is uniform (clamped when open, periodic when closed)");
    std::vector<Vec2> control = read_xy_list(e.at("control_points"));
    s.closed = e.has("closed") && e.at("closed").boolean();
    if (int(control.size()) < degree + 1 || (s.closed && control.size() < 3))
      fail(std::to_string(control.size()) + " control points are too few for degree " + std::to_string(degree) +
           " (at least " + std::to_string(std::max(degree + 1, s.closed ? 3 : 2)) + ")");
    for (std::size_t i = 0; i + 1 < control.size(); ++i)
      if (control[i] == control[i + 1]) fail("control points " + std::to_string(i) + " and " + std::to_string(i + 1) +
                                             " coincide at " + point_text(control[i]));
    auto spline = std::make_shared<BSplineCurve>(control, degree, s.closed);
    if (!(spline->length() > 0)) fail("the curve has zero length");
    s.corners = {spline->point_at(0)};
    if (!s.closed) {
      s.corners.push_back(spline->point_at(spline->length()));
      if (distance(s.corners[0], s.corners[1]) == 0) fail("an open B-spline must not end where it starts; set \"closed\": true");
    }
    s.curves = {spline};
  }
  if (s.curves.empty()) {  // straight pieces between the corners
    const std::size_t n = s.corners.size();
    for (std::size_t i = 0; i + 1 < n + (s.closed ? 1 : 0); ++i)
      s.curves.push_back(std::make_shared<LineCurve>(s.corners[i], s.corners[(i + 1) % n]));
  }
  return s;
}

// Points closer than `tolerance` are one vertex (a hash grid of cell `tolerance`).
class VertexMerger {
 public:
  VertexMerger(std::vector<Vec2>& vertices, double tolerance) : vertices_(vertices), tol_(tolerance) {}
  int add(Vec2 p) {
    const long long cx = cell(p.x), cy = cell(p.y);
    for (long long y = cy - 1; y <= cy + 1; ++y)
      for (long long x = cx - 1; x <= cx + 1; ++x) {
        const auto it = cells_.find(key(x, y));
        if (it == cells_.end()) continue;
        for (const int v : it->second)
          if (distance(vertices_[v], p) <= tol_) return v;
      }
    const int v = int(vertices_.size());
    vertices_.push_back(p);
    cells_[key(cx, cy)].push_back(v);
    return v;
  }

 private:
  long long cell(double c) const {
    constexpr double limit = 4e18;  // inside long long's range: the conversion of a larger value is undefined
    return static_cast<long long>(std::clamp(std::floor(c / tol_), -limit, limit));
  }
  // Unsigned arithmetic wraps where signed would overflow (cells of coordinates near 1e9 / tol).
  static long long key(long long x, long long y) {
    return static_cast<long long>(static_cast<unsigned long long>(x) * 1000003ULL + static_cast<unsigned long long>(y));
  }
  std::vector<Vec2>& vertices_;
  double tol_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

}  // namespace

ScalarExpr parse_scalar(const JsonCursor& value) {
  ScalarExpr s;
  if (value.value().is_number()) {
    s.constant = value.number();
    s.expr = number_text(s.constant);
    return s;
  }
  if (!value.value().is_string()) value.fail("expected a number or an expression string of x, y, t");
  const std::string text = value.string();
  const Expression e(text, value.context());
  if (e.is_constant()) {
    s.constant = e.constant();
    s.expr = number_text(s.constant);
    return s;
  }
  s.expr = text;
  s.is_constant = false;
  return s;
}

ProblemImport read_problem(const std::string& path, const Json& document) {
  check_format_header(document, path, "offsetmesh-problem", 1);
  ProblemImport result;
  BoundaryModel& m = result.model;
  SystemFile& sys = result.system;
  m.source = path;
  const JsonCursor root(document, path);
  m.units = root.string_or("units", "1");
  if (root.has("boundary_resolution")) m.boundary_resolution = int(root.at("boundary_resolution").integer_in(1, INT_MAX));
  if (root.has("physics_resolution")) m.physics_resolution = int(root.at("physics_resolution").integer_in(0, INT_MAX));
  if (m.boundary_resolution <= 0) root.at("boundary_resolution").fail("must be a positive integer");
  if (m.physics_resolution < 0) root.at("physics_resolution").fail("must be >= 0 (0: no physics)");
  if (root.has("convex_hull")) m.convex_hull = root.at("convex_hull").boolean();
  if (root.has("mesh")) {
    if (!root.at("mesh").value().is_object()) root.at("mesh").fail("expected an object of mesh parameters");
    result.mesh = root.at("mesh").value();
  }

  // 1. Entities, their corners merged into shared vertices.
  const JsonCursor entities = root.at("entities");
  std::vector<EntityShape> shapes;
  std::map<std::string, int> entity_index;
  for (std::size_t i = 0; i < entities.size(); ++i) {
    shapes.push_back(read_entity(entities.at(i)));
    if (!entity_index.emplace(shapes.back().name, int(i)).second)
      entities.at(i).at("name").fail("entity name '" + shapes.back().name + "' is used twice");
  }
  if (shapes.empty()) entities.fail("no entities: the problem has no boundary");
  BoundingBox box;
  for (const EntityShape& s : shapes)
    for (const auto& c : s.curves)
      for (const Vec2& p : c->extent_points()) box.add(p);
  const double tolerance = chain_tolerance_rel * box.largest_extent();
  VertexMerger merger(m.vertices, tolerance);
  for (EntityShape& s : shapes) {
    for (const Vec2& p : s.corners) s.corner_vertex.push_back(merger.add(p));
    for (std::size_t i = 0; i + 1 < s.corner_vertex.size(); ++i)
      if (s.corner_vertex[i] == s.corner_vertex[i + 1])
        throw InputError(path + ": " + s.label + ": zero-length segment " + std::to_string(i) + " from " +
                         point_text(s.corners[i]) + " to " + point_text(s.corners[i + 1]));
    if (!s.closed && s.corner_vertex.front() == s.corner_vertex.back() && s.type != "polyline")
      throw InputError(path + ": " + s.label + ": its ends coincide at " + point_text(s.corners.front()) +
                       "; make it closed");
    m.entities.push_back(s.label);
  }

  // 2. Loops: declared ones, and every closed entity as a loop of its own name.
  std::map<std::string, int> loop_index;
  std::vector<std::vector<int>> loop_entities;
  auto add_loop = [&](LoopRef loop, std::vector<int> members) {
    loop_index[loop.name] = int(m.loops.size());
    m.loops.push_back(std::move(loop));
    loop_entities.push_back(std::move(members));
  };
  // Pieces are created per entity below; loops refer to entities first and are resolved after.
  struct PendingLoop { std::string name; std::vector<int> entities; std::vector<bool> reversed; };
  std::vector<PendingLoop> pending;
  if (root.has("loops")) {
    const JsonCursor loops = root.at("loops");
    for (std::size_t i = 0; i < loops.size(); ++i) {
      const JsonCursor l = loops.at(i);
      PendingLoop loop;
      loop.name = l.at("name").string();
      const std::string label = "loop '" + loop.name + "'";
      if (entity_index.count(loop.name) && shapes[entity_index[loop.name]].closed)
        l.at("name").fail(label + ": the name is already the implicit loop of the closed entity '" + loop.name + "'");
      for (const PendingLoop& other : pending)
        if (other.name == loop.name) l.at("name").fail(label + ": loop name used twice");
      const JsonCursor members = l.at("entities");
      std::set<int> used;
      for (std::size_t k = 0; k < members.size(); ++k) {
        const std::string name = members.at(k).string();
        const auto it = entity_index.find(name);
        if (it == entity_index.end()) members.at(k).fail(label + ": entity '" + name + "' is not defined");
        if (!used.insert(it->second).second) members.at(k).fail(label + ": entity '" + name + "' appears twice");
        loop.entities.push_back(it->second);
      }
      if (loop.entities.empty()) members.fail(label + ": no entities");
      // Chain the entities end to end, each forwards or backwards.
      if (loop.entities.size() == 1) {
        const EntityShape& s = shapes[loop.entities[0]];
        if (!s.closed && s.start() != s.end())
          l.fail(label + ": its only entity " + s.label + " is open: its ends " + point_text(m.vertices[s.start()]) +
                 " and " + point_text(m.vertices[s.end()]) + " are " +
                 number_text(distance(m.vertices[s.start()], m.vertices[s.end()])) + " apart");
        loop.reversed.push_back(false);
      } else {
        for (const int e : loop.entities)
          if (shapes[e].closed) l.fail(label + ": " + shapes[e].label + " is closed; it forms a loop on its own");
        const EntityShape& first = shapes[loop.entities[0]];
        const EntityShape& second = shapes[loop.entities[1]];
        const bool first_forward = first.end() == second.start() || first.end() == second.end();
        const bool first_backward = first.start() == second.start() || first.start() == second.end();
        int current = -1;
        if (first_forward || first_backward) {
          loop.reversed.push_back(!first_forward);
          current = first_forward ? first.end() : first.start();
        } else {
          double best = INFINITY;
          Vec2 pa, pb;
          for (const int a : {first.start(), first.end()})
            for (const int b : {second.start(), second.end()})
              if (distance(m.vertices[a], m.vertices[b]) < best) {
                best = distance(m.vertices[a], m.vertices[b]);
                pa = m.vertices[a];
                pb = m.vertices[b];
              }
          l.fail(label + ": " + first.label + " and " + second.label + " do not chain: the nearest ends " +
                 point_text(pa) + " and " + point_text(pb) + " are " + number_text(best) + " apart (tolerance " +
                 number_text(tolerance) + ")");
        }
        for (std::size_t k = 1; k < loop.entities.size(); ++k) {
          const EntityShape& s = shapes[loop.entities[k]];
          const EntityShape& prev = shapes[loop.entities[k - 1]];
          if (s.start() == current) { loop.reversed.push_back(false); current = s.end(); }
          else if (s.end() == current) { loop.reversed.push_back(true); current = s.start(); }
          else {
            const Vec2 c = m.vertices[current];
            const Vec2 near = distance(c, m.vertices[s.start()]) <= distance(c, m.vertices[s.end()]) ? m.vertices[s.start()]
                                                                                                   : m.vertices[s.end()];
            l.fail(label + ": " + s.label + " does not chain to " + prev.label + ": gap " + number_text(distance(c, near)) +
                   " between " + point_text(c) + " and " + point_text(near));
          }
        }
        const int begin = loop.reversed[0] ? first.end() : first.start();
        if (current != begin) {
          const EntityShape& last = shapes[loop.entities.back()];
          l.fail(label + " does not close: gap " + number_text(distance(m.vertices[current], m.vertices[begin])) +
                 " between the end of " + last.label + " at " + point_text(m.vertices[current]) + " and the start of " +
                 first.label + " at " + point_text(m.vertices[begin]));
        }
      }
      pending.push_back(std::move(loop));
    }
  }
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (shapes[i].closed) pending.push_back({shapes[i].name, {int(i)}, {false}});

  // 3. Boundary groups: entity "group" keys and the "groups" object (members are entities or loops);
  //    an entity in no group is a group of its own name.
  std::vector<std::string> group_of(shapes.size());
  auto assign = [&](int e, const std::string& group, const JsonCursor& where) {
    if (!group_of[e].empty() && group_of[e] != group)
      where.fail(shapes[e].label + " is in two boundary groups, '" + group_of[e] + "' and '" + group + "'");
    group_of[e] = group;
  };
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (entities.at(i).has("group")) assign(int(i), entities.at(i).at("group").string(), entities.at(i).at("group"));
  std::vector<std::string> group_names;
  if (root.has("groups")) {
    const JsonCursor groups = root.at("groups");
    if (!groups.value().is_object()) groups.fail("expected an object {\"group name\": [entity or loop names]}");
    for (const auto& [name, members_json] : groups.value().items()) {
      const JsonCursor members = groups.at(name);
      group_names.push_back(name);
      for (std::size_t k = 0; k < members.size(); ++k) {
        const std::string member = members.at(k).string();
        bool found = false;
        for (const PendingLoop& loop : pending)
          if (loop.name == member) {
            for (const int e : loop.entities) assign(e, name, members.at(k));
            found = true;
            break;
          }
        if (!found) {
          const auto it = entity_index.find(member);
          if (it == entity_index.end())
            members.at(k).fail("group '" + name + "': '" + member + "' is neither an entity nor a loop");
          assign(it->second, name, members.at(k));
        }
      }
    }
  }
  std::map<std::string, int> group_id;
  auto add_group = [&](const std::string& name) {
    if (group_id.count(name)) return;
    const int id = int(m.groups.size()) + 1;
    group_id[name] = id;
    m.groups.push_back({id, name});
  };
  for (const std::string& name : group_names) add_group(name);
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    if (group_of[i].empty()) group_of[i] = shapes[i].name;
    add_group(group_of[i]);
  }

  // 4. Pieces, then the loops in piece terms.
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    EntityShape& s = shapes[i];
    const std::size_t n = s.corner_vertex.size();
    for (std::size_t k = 0; k < s.curves.size(); ++k) {
      s.pieces.push_back(int(m.pieces.size()));
      m.pieces.push_back({s.curves[k], s.corner_vertex[k], s.corner_vertex[(k + 1) % n], int(i), group_id[group_of[i]]});
    }
  }
  for (const PendingLoop& p : pending) {
    LoopRef loop;
    loop.name = p.name;
    for (std::size_t k = 0; k < p.entities.size(); ++k) {
      std::vector<int> pieces = shapes[p.entities[k]].pieces;
      if (p.reversed[k]) std::reverse(pieces.begin(), pieces.end());
      for (const int piece : pieces) {
        loop.pieces.push_back(piece);
        loop.reversed.push_back(p.reversed[k]);
      }
    }
    add_loop(loop, p.entities);
  }

  // 5. Materials.
  std::set<std::string> material_names;
  if (root.has("materials")) {
    const JsonCursor materials = root.at("materials");
    if (!materials.value().is_object()) materials.fail("expected an object {\"material name\": {c, k, omega, Ta}}");
    for (const auto& [name, value] : materials.value().items()) {
      const JsonCursor mc = materials.at(name);
      const std::string label = "material '" + name + "'";
      MaterialProps props;
      props.id = int(sys.materials.size()) + 1;
      props.name = name;
      props.c = mc.number_or("c", 1.0);
      if (!(props.c > 0)) mc.at("c").fail(label + ": heat capacity c must be > 0");
      if (mc.has("k")) {
        const JsonCursor k = mc.at("k");
        if (k.value().is_number()) {
          const double v = k.number();
          props.k[0] = v; props.k[1] = 0; props.k[2] = 0; props.k[3] = v;
        } else {
          if (k.size() != 2 || k.at(std::size_t(0)).size() != 2 || k.at(std::size_t(1)).size() != 2)
            k.fail(label + ": k is a number or a 2x2 array [[kxx, kxy], [kyx, kyy]]");
          for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) props.k[2 * r + c] = k.at(std::size_t(r)).at(std::size_t(c)).number();
        }
        const double det = props.k[0] * props.k[3] - props.k[1] * props.k[2];
        constexpr double symmetry_tolerance_rel = 1e-12;
        if (std::fabs(props.k[1] - props.k[2]) > symmetry_tolerance_rel * (std::fabs(props.k[0]) + std::fabs(props.k[3])))
          k.fail(label + ": the conductivity tensor must be symmetric");
        if (!(props.k[0] > 0) || !(det > 0)) k.fail(label + ": the conductivity must be positive definite");
      }
      props.omega = mc.number_or("omega", 0.0);
      if (!(props.omega >= 0)) mc.at("omega").fail(label + ": perfusion omega must be >= 0");
      props.Ta = mc.number_or("Ta", 0.0);
      sys.materials.push_back(props);
      material_names.insert(name);
    }
  }
  auto material_list = [&] {
    std::string list;
    for (const auto& n : material_names) list += (list.empty() ? "" : ", ") + n;
    return list.empty() ? std::string("none") : list;
  };
  auto require_material = [&](const std::string& name, const JsonCursor& where, const std::string& who) {
    if (!material_names.count(name))
      where.fail(who + ": material '" + name + "' is not defined in \"materials\" (defined: " + material_list() + ")");
  };

  // 6. Regions and holes.
  auto find_loop = [&](const JsonCursor& where, const std::string& who) {
    const std::string name = where.string();
    const auto it = loop_index.find(name);
    if (it == loop_index.end())
      where.fail(who + ": '" + name + "' is not a loop (declare it in \"loops\", or name a closed entity)");
    return it->second;
  };
  if (root.has("regions")) {
    const JsonCursor regions = root.at("regions");
    for (std::size_t i = 0; i < regions.size(); ++i) {
      const JsonCursor r = regions.at(i);
      RegionDef def;
      def.name = r.string_or("name", "region-" + std::to_string(i + 1));
      const std::string label = "region '" + def.name + "'";
      def.material = r.at("material").string();
      require_material(def.material, r.at("material"), label);
      if (r.has("max_size")) {
        def.max_size = r.at("max_size").number();
        if (!(*def.max_size > 0)) r.at("max_size").fail(label + ": max_size must be > 0");
      }
      if (r.has("seed")) {
        def.seed = read_xy(r.at("seed"));
      } else if (r.has("loop")) {
        const int loop = find_loop(r.at("loop"), label);
        if (loop_entities[loop].size() == 1) def.loop_entity = loop_entities[loop][0];
        m.seed_requests.push_back({loop, int(m.regions.size())});
      } else {
        r.fail(label + ": give a \"loop\" or a \"seed\" point");
      }
      m.regions.push_back(def);
    }
  }
  if (root.has("holes")) {
    const JsonCursor holes = root.at("holes");
    for (std::size_t i = 0; i < holes.size(); ++i) {
      const JsonCursor h = holes.at(i);
      if (h.value().is_string()) m.seed_requests.push_back({find_loop(h, "hole"), -1});
      else if (h.has("loop")) m.seed_requests.push_back({find_loop(h.at("loop"), "hole"), -1});
      else if (h.has("seed")) m.holes.push_back(read_xy(h.at("seed")));
      else h.fail("a hole is a loop name, {\"loop\": name} or {\"seed\": [x, y]}");
    }
  }
  m.default_material = root.string_or("default_material", material_names.size() == 1 ? *material_names.begin() : "default");
  if (!material_names.count(m.default_material)) {
    if (root.has("default_material")) require_material(m.default_material, root.at("default_material"), "default_material");
    // Faces no region names take "default", with unit properties.
    MaterialProps props;
    props.id = int(sys.materials.size()) + 1;
    props.name = m.default_material;
    sys.materials.push_back(props);
    material_names.insert(props.name);
  }

  // 7. Boundary conditions, sources, time, exact solution.
  sys.groups = m.groups;
  sys.physics_resolution = m.physics_resolution;
  if (root.has("boundary_conditions")) {
    const JsonCursor bcs = root.at("boundary_conditions");
    std::set<std::string> done;
    for (std::size_t i = 0; i < bcs.size(); ++i) {
      const JsonCursor b = bcs.at(i);
      BoundaryCondition bc;
      bc.group_name = b.at("group").string();
      const std::string label = "boundary condition on group '" + bc.group_name + "'";
      if (!group_id.count(bc.group_name)) {
        std::string list;
        for (const auto& g : m.groups) list += (list.empty() ? "" : ", ") + g.name;
        b.at("group").fail(label + ": no such boundary group (groups: " + list + ")");
      }
      if (!done.insert(bc.group_name).second) b.fail(label + ": the group already has a boundary condition");
      bc.group = group_id[bc.group_name];
      const std::string type = b.at("type").string();
      if (type == "dirichlet") {
        bc.type = BcType::dirichlet;
        bc.value = parse_scalar(b.has("T") ? b.at("T") : b.at("value"));
      } else if (type == "neumann") {
        bc.type = BcType::neumann;
        bc.value = parse_scalar(b.has("q") ? b.at("q") : b.at("value"));
      } else if (type == "robin") {
        bc.type = BcType::robin;
        bc.h = parse_scalar(b.at("h"));
        bc.Tamb = parse_scalar(b.at("Tamb"));
      } else {
        b.at("type").fail(label + ": unknown type '" + type + "' (dirichlet, neumann or robin)");
      }
      sys.boundary_conditions.push_back(bc);
    }
  }
  if (root.has("sources")) {
    const JsonCursor sources = root.at("sources");
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const JsonCursor s = sources.at(i);
      Source src;
      src.name = s.string_or("name", "source-" + std::to_string(i + 1));
      const std::string label = "source '" + src.name + "'";
      const std::string type = s.at("type").string();
      src.strength = parse_scalar(s.at("strength"));
      if (type == "area") {
        src.type = SourceType::area;
        src.material = s.string_or("material", "");
        if (!src.material.empty()) require_material(src.material, s.at("material"), label);
      } else if (type == "disc") {
        src.type = SourceType::disc;
        src.center = read_xy(s.at("center"));
        src.radius = s.at("radius").number();
        if (!(src.radius > 0)) s.at("radius").fail(label + ": radius must be > 0");
      } else if (type == "point") {
        src.type = SourceType::point;
        src.center = read_xy(s.has("at") ? s.at("at") : s.at("center"));
      } else {
        s.at("type").fail(label + ": unknown type '" + type + "' (area, disc or point)");
      }
      sys.sources.push_back(src);
    }
  }
  if (root.has("time")) {
    const JsonCursor t = root.at("time");
    TimeSettings& ts = sys.time;
    const std::string mode = t.string_or("mode", "steady");
    if (mode != "steady" && mode != "transient") t.at("mode").fail("time mode '" + mode + "' is steady or transient");
    ts.transient = mode == "transient";
    ts.theta = t.number_or("theta", 1.0);
    if (!(ts.theta >= 0 && ts.theta <= 1)) t.at("theta").fail("theta must lie in [0, 1]");
    if (t.has("dt")) ts.dt = t.at("dt").number();
    if (t.has("fourier")) ts.fourier = t.at("fourier").number();
    if (t.has("steps")) ts.steps = int(t.at("steps").integer_in(1, INT_MAX));
    if (t.has("end_time")) ts.end_time = t.at("end_time").number();
    if (t.has("initial")) ts.initial = parse_scalar(t.at("initial"));
    ts.initial_solution = t.string_or("initial_solution", "");
    if (t.has("output_every")) ts.output_every = int(t.at("output_every").integer_in(1, INT_MAX));
    if (ts.output_every < 1) t.at("output_every").fail("output_every must be >= 1");
    if (ts.dt && !(*ts.dt > 0)) t.at("dt").fail("dt must be > 0");
    if (ts.fourier && !(*ts.fourier > 0)) t.at("fourier").fail("fourier must be > 0");
    if (ts.steps && *ts.steps < 1) t.at("steps").fail("steps must be >= 1");
    if (ts.end_time && !(*ts.end_time > 0)) t.at("end_time").fail("end_time must be > 0");
    if (ts.transient) {
      if (ts.dt.has_value() == ts.fourier.has_value()) t.fail("a transient run needs exactly one of \"dt\" and \"fourier\"");
      if (!ts.steps && !ts.end_time) t.fail("a transient run needs \"steps\" or \"end_time\"");
    }
  }
  if (root.has("exact")) {
    const ScalarExpr exact = parse_scalar(root.at("exact"));
    sys.exact = exact.expr;
  }
  return result;
}

}  // namespace offsetmesh::data_input
