#include "tools/data_input/problem_reader.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "formats/physics_json.hpp"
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

[[noreturn]] void fail_shape(const JsonCursor& e, const EntityShape& s, const std::string& message) {
  e.fail(s.label + ": " + message);
}

void read_rectangle(const JsonCursor& e, EntityShape& s) {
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
    fail_shape(e, s, "zero or negative width or height: min " + point_text(lo) + ", max " + point_text(hi));
  s.corners = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
  s.closed = true;
}

void read_circle(const JsonCursor& e, EntityShape& s) {
  const Vec2 c = read_xy(e.at("center"));
  const double r = e.at("radius").number();
  if (!(r > 0)) fail_shape(e, s, "radius " + number_text(r) + " must be > 0");
  const double start = e.number_or("start_deg", 0.0) * M_PI / 180;
  auto arc = std::make_shared<ArcCurve>(c, r, start, 2 * M_PI);
  s.corners = {arc->point_at(0)};
  s.curves = {arc};
  s.closed = true;
}

void read_polyline(const JsonCursor& e, EntityShape& s) {
  s.corners = read_xy_list(e.at("points"));
  s.closed = e.has("closed") && e.at("closed").boolean();
  // A repeated first point at the end closes the polyline.
  if (s.corners.size() > 2 && s.corners.back() == s.corners.front()) {
    s.corners.pop_back();
    s.closed = true;
  }
  if (s.corners.size() < 2) fail_shape(e, s, "a polyline needs at least 2 points");
  if (s.closed && s.corners.size() < 3) fail_shape(e, s, "a closed polyline needs at least 3 points");
  const std::size_t n = s.corners.size();
  for (std::size_t i = 0; i + 1 < n + (s.closed ? 1 : 0); ++i) {
    const Vec2 a = s.corners[i], b = s.corners[(i + 1) % n];
    if (a == b) fail_shape(e, s, "zero-length segment " + std::to_string(i) + " at " + point_text(a));
  }
  std::map<std::pair<double, double>, std::size_t> seen;
  for (std::size_t i = 0; i < n; ++i) {
    const auto [it, inserted] = seen.try_emplace({s.corners[i].x, s.corners[i].y}, i);
    if (!inserted)
      fail_shape(e, s, "duplicate point " + point_text(s.corners[i]) + ": points " + std::to_string(it->second) +
                           " and " + std::to_string(i) + " coincide");
  }
}

// An arc through three points [start, through, end].
std::shared_ptr<ArcCurve> read_arc_by_points(const JsonCursor& e, EntityShape& s) {
  const std::vector<Vec2> p = read_xy_list(e.at("points"));
  if (p.size() != 3) fail_shape(e, s, "an arc by points needs exactly 3 points [start, through, end]");
  const double turn = orient2d(p[0], p[1], p[2]);
  if (p[0] == p[2] || std::fabs(turn) <= 1e-14 * dot(p[2] - p[0], p[2] - p[0]))
    fail_shape(e, s, "the three points " + point_text(p[0]) + ", " + point_text(p[1]) + ", " + point_text(p[2]) +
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
  s.corners = {p[0], p[2]};
  return std::make_shared<ArcCurve>(center, r, a0, sweep);
}

// An arc by center, radius, start_deg and end_deg.
std::shared_ptr<ArcCurve> read_arc_by_angles(const JsonCursor& e, EntityShape& s) {
  const Vec2 c = read_xy(e.at("center"));
  const double r = e.at("radius").number();
  if (!(r > 0)) fail_shape(e, s, "radius " + number_text(r) + " must be > 0");
  const double a0 = e.at("start_deg").number(), a1 = e.at("end_deg").number();
  const double sweep = a1 - a0;
  if (sweep == 0 || std::fabs(sweep) > 360)
    fail_shape(e, s, "sweep end_deg - start_deg = " + number_text(sweep) + " must be nonzero and at most 360 in size");
  if (std::fabs(sweep) == 360) fail_shape(e, s, "a full turn is a circle; use type \"circle\"");
  auto arc = std::make_shared<ArcCurve>(c, r, a0 * M_PI / 180, sweep * M_PI / 180);
  s.corners = {arc->point_at(0), arc->point_at(arc->length())};
  return arc;
}

void read_arc(const JsonCursor& e, EntityShape& s) {
  s.curves = {e.has("points") ? read_arc_by_points(e, s) : read_arc_by_angles(e, s)};
}

void read_bspline(const JsonCursor& e, EntityShape& s) {
  const int degree = e.has("degree") ? int(e.at("degree").integer_in(INT_MIN, INT_MAX)) : 3;
  if (degree < 1 || degree > max_bspline_degree)
    e.at("degree").fail(s.label + ": degree " + std::to_string(degree) + " is not supported (1, 2 or 3)");
  if (e.has("knots") || e.has("weights"))
    fail_shape(e, s, "custom knots and weights are not supported: the spline is uniform (clamped when open, periodic when closed)");
  std::vector<Vec2> control = read_xy_list(e.at("control_points"));
  s.closed = e.has("closed") && e.at("closed").boolean();
  if (int(control.size()) < degree + 1 || (s.closed && control.size() < 3))
    fail_shape(e, s, std::to_string(control.size()) + " control points are too few for degree " + std::to_string(degree) +
                         " (at least " + std::to_string(std::max(degree + 1, s.closed ? 3 : 2)) + ")");
  for (std::size_t i = 0; i + 1 < control.size(); ++i)
    if (control[i] == control[i + 1])
      fail_shape(e, s, "control points " + std::to_string(i) + " and " + std::to_string(i + 1) + " coincide at " +
                           point_text(control[i]));
  auto spline = std::make_shared<BSplineCurve>(control, degree, s.closed);
  if (!(spline->length() > 0)) fail_shape(e, s, "the curve has zero length");
  s.corners = {spline->point_at(0)};
  if (!s.closed) {
    s.corners.push_back(spline->point_at(spline->length()));
    if (distance(s.corners[0], s.corners[1]) == 0)
      fail_shape(e, s, "an open B-spline must not end where it starts; set \"closed\": true");
  }
  s.curves = {spline};
}

EntityShape read_entity(const JsonCursor& e) {
  EntityShape s;
  s.name = e.at("name").string();
  s.type = e.at("type").string();
  s.label = s.type + " '" + s.name + "'";
  if (!entity_types.count(s.type))
    e.at("type").fail("entity '" + s.name + "' has unknown type '" + s.type +
                      "' (known: rectangle, circle, polyline, arc, bspline)");
  if (s.type == "rectangle") read_rectangle(e, s);
  else if (s.type == "circle") read_circle(e, s);
  else if (s.type == "polyline") read_polyline(e, s);
  else if (s.type == "arc") read_arc(e, s);
  else if (s.type == "bspline") read_bspline(e, s);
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

// Reads one problem document into a ProblemImport, section by section; run() lists the sections.
// The members carry what later sections refer to: entity and loop names, groups, materials.
class ProblemReader {
 public:
  ProblemReader(const std::string& path, const Json& document)
      : path_(path), root_(document, path), m_(result_.model), sys_(result_.system) {}

  ProblemImport run() {
    read_settings();
    read_entities();           // 1. entities, their corners merged into shared vertices
    read_declared_loops();     // 2. loops: declared ones, and every closed entity as a loop of its own name
    add_entity_loops();
    assign_groups();           // 3. boundary groups
    make_pieces_and_loops();   // 4. pieces, then the loops in piece terms
    read_materials();          // 5. materials
    read_regions();            // 6. regions and holes
    read_holes();
    add_default_material();
    read_boundary_conditions();  // 7. boundary conditions, sources, time, exact solution
    read_sources();
    read_time();
    read_exact();
    return std::move(result_);
  }

 private:
  // Pieces are created per entity; loops refer to entities first and are resolved after.
  struct PendingLoop { std::string name; std::vector<int> entities; std::vector<bool> reversed; };

  void read_settings();
  void read_entities();
  void merge_corners();
  void read_declared_loops();
  PendingLoop read_loop(const JsonCursor& l);
  void chain_loop(const JsonCursor& l, const std::string& label, PendingLoop& loop) const;
  int chain_first_pair(const JsonCursor& l, const std::string& label, PendingLoop& loop) const;
  void add_entity_loops();
  void assign_group(int e, const std::string& group, const JsonCursor& where);
  void read_group_members(const std::string& name, const JsonCursor& members);
  void assign_groups();
  void add_group(const std::string& name);
  void make_pieces_and_loops();
  void read_materials();
  MaterialProps read_material(const std::string& name, const JsonCursor& mc) const;
  std::string material_list() const;
  void require_material(const std::string& name, const JsonCursor& where, const std::string& who) const;
  int find_loop(const JsonCursor& where, const std::string& who) const;
  void read_regions();
  void read_holes();
  void add_default_material();
  void read_boundary_conditions();
  BoundaryCondition read_boundary_condition(const JsonCursor& b, std::set<std::string>& done) const;
  void read_sources();
  Source read_source(const JsonCursor& s, std::size_t i) const;
  void read_time();
  void read_exact();

  const std::string& path_;
  const JsonCursor root_;
  ProblemImport result_;
  BoundaryModel& m_;
  SystemFile& sys_;
  std::vector<EntityShape> shapes_;
  std::map<std::string, int> entity_index_;
  double tolerance_ = 0;
  std::vector<PendingLoop> pending_;
  std::map<std::string, int> loop_index_;
  std::vector<std::vector<int>> loop_entities_;
  std::vector<std::string> group_of_;
  std::vector<std::string> group_names_;
  std::map<std::string, int> group_id_;
  std::set<std::string> material_names_;
};

void ProblemReader::read_settings() {
  m_.source = path_;
  m_.units = root_.string_or("units", "1");
  if (root_.has("boundary_resolution")) m_.boundary_resolution = int(root_.at("boundary_resolution").integer_in(1, INT_MAX));
  if (root_.has("physics_resolution")) m_.physics_resolution = int(root_.at("physics_resolution").integer_in(0, INT_MAX));
  if (m_.boundary_resolution <= 0) root_.at("boundary_resolution").fail("must be a positive integer");
  if (m_.physics_resolution < 0) root_.at("physics_resolution").fail("must be >= 0 (0: no physics)");
  if (root_.has("convex_hull")) m_.convex_hull = root_.at("convex_hull").boolean();
  if (root_.has("mesh")) {
    if (!root_.at("mesh").value().is_object()) root_.at("mesh").fail("expected an object of mesh parameters");
    result_.mesh = root_.at("mesh").value();
  }
}

void ProblemReader::read_entities() {
  const JsonCursor entities = root_.at("entities");
  for (std::size_t i = 0; i < entities.size(); ++i) {
    shapes_.push_back(read_entity(entities.at(i)));
    if (!entity_index_.emplace(shapes_.back().name, int(i)).second)
      entities.at(i).at("name").fail("entity name '" + shapes_.back().name + "' is used twice");
  }
  if (shapes_.empty()) entities.fail("no entities: the problem has no boundary");
  merge_corners();
}

void ProblemReader::merge_corners() {
  BoundingBox box;
  for (const EntityShape& s : shapes_)
    for (const auto& c : s.curves)
      for (const Vec2& p : c->extent_points()) box.add(p);
  tolerance_ = chain_tolerance_rel * box.largest_extent();
  VertexMerger merger(m_.vertices, tolerance_);
  for (EntityShape& s : shapes_) {
    for (const Vec2& p : s.corners) s.corner_vertex.push_back(merger.add(p));
    for (std::size_t i = 0; i + 1 < s.corner_vertex.size(); ++i)
      if (s.corner_vertex[i] == s.corner_vertex[i + 1])
        throw InputError(path_ + ": " + s.label + ": zero-length segment " + std::to_string(i) + " from " +
                         point_text(s.corners[i]) + " to " + point_text(s.corners[i + 1]));
    if (!s.closed && s.corner_vertex.front() == s.corner_vertex.back() && s.type != "polyline")
      throw InputError(path_ + ": " + s.label + ": its ends coincide at " + point_text(s.corners.front()) +
                       "; make it closed");
    m_.entities.push_back(s.label);
  }
}

void ProblemReader::read_declared_loops() {
  if (!root_.has("loops")) return;
  const JsonCursor loops = root_.at("loops");
  for (std::size_t i = 0; i < loops.size(); ++i) pending_.push_back(read_loop(loops.at(i)));
}

ProblemReader::PendingLoop ProblemReader::read_loop(const JsonCursor& l) {
  PendingLoop loop;
  loop.name = l.at("name").string();
  const std::string label = "loop '" + loop.name + "'";
  if (entity_index_.count(loop.name) && shapes_[entity_index_[loop.name]].closed)
    l.at("name").fail(label + ": the name is already the implicit loop of the closed entity '" + loop.name + "'");
  for (const PendingLoop& other : pending_)
    if (other.name == loop.name) l.at("name").fail(label + ": loop name used twice");
  const JsonCursor members = l.at("entities");
  std::set<int> used;
  for (std::size_t k = 0; k < members.size(); ++k) {
    const std::string name = members.at(k).string();
    const auto it = entity_index_.find(name);
    if (it == entity_index_.end()) members.at(k).fail(label + ": entity '" + name + "' is not defined");
    if (!used.insert(it->second).second) members.at(k).fail(label + ": entity '" + name + "' appears twice");
    loop.entities.push_back(it->second);
  }
  if (loop.entities.empty()) members.fail(label + ": no entities");
  chain_loop(l, label, loop);
  return loop;
}

// Chains the loop's entities end to end, each forwards or backwards (loop.reversed).
void ProblemReader::chain_loop(const JsonCursor& l, const std::string& label, PendingLoop& loop) const {
  const std::vector<Vec2>& v = m_.vertices;
  if (loop.entities.size() == 1) {
    const EntityShape& s = shapes_[loop.entities[0]];
    if (!s.closed && s.start() != s.end())
      l.fail(label + ": its only entity " + s.label + " is open: its ends " + point_text(v[s.start()]) + " and " +
             point_text(v[s.end()]) + " are " + number_text(distance(v[s.start()], v[s.end()])) + " apart");
    loop.reversed.push_back(false);
    return;
  }
  for (const int e : loop.entities)
    if (shapes_[e].closed) l.fail(label + ": " + shapes_[e].label + " is closed; it forms a loop on its own");
  int current = chain_first_pair(l, label, loop);
  for (std::size_t k = 1; k < loop.entities.size(); ++k) {
    const EntityShape& s = shapes_[loop.entities[k]];
    const EntityShape& prev = shapes_[loop.entities[k - 1]];
    if (s.start() == current) { loop.reversed.push_back(false); current = s.end(); }
    else if (s.end() == current) { loop.reversed.push_back(true); current = s.start(); }
    else {
      const Vec2 c = v[current];
      const Vec2 near = distance(c, v[s.start()]) <= distance(c, v[s.end()]) ? v[s.start()] : v[s.end()];
      l.fail(label + ": " + s.label + " does not chain to " + prev.label + ": gap " + number_text(distance(c, near)) +
             " between " + point_text(c) + " and " + point_text(near));
    }
  }
  const EntityShape& first = shapes_[loop.entities[0]];
  const int begin = loop.reversed[0] ? first.end() : first.start();
  if (current != begin) {
    const EntityShape& last = shapes_[loop.entities.back()];
    l.fail(label + " does not close: gap " + number_text(distance(v[current], v[begin])) + " between the end of " +
           last.label + " at " + point_text(v[current]) + " and the start of " + first.label + " at " +
           point_text(v[begin]));
  }
}

// The direction of the loop's first entity, from the end it shares with the second; returns the
// vertex the chain continues from.
int ProblemReader::chain_first_pair(const JsonCursor& l, const std::string& label, PendingLoop& loop) const {
  const EntityShape& first = shapes_[loop.entities[0]];
  const EntityShape& second = shapes_[loop.entities[1]];
  const bool first_forward = first.end() == second.start() || first.end() == second.end();
  const bool first_backward = first.start() == second.start() || first.start() == second.end();
  if (first_forward || first_backward) {
    loop.reversed.push_back(!first_forward);
    return first_forward ? first.end() : first.start();
  }
  double best = INFINITY;
  Vec2 pa, pb;
  for (const int a : {first.start(), first.end()})
    for (const int b : {second.start(), second.end()})
      if (distance(m_.vertices[a], m_.vertices[b]) < best) {
        best = distance(m_.vertices[a], m_.vertices[b]);
        pa = m_.vertices[a];
        pb = m_.vertices[b];
      }
  l.fail(label + ": " + first.label + " and " + second.label + " do not chain: the nearest ends " + point_text(pa) +
         " and " + point_text(pb) + " are " + number_text(best) + " apart (tolerance " + number_text(tolerance_) + ")");
}

void ProblemReader::add_entity_loops() {
  for (std::size_t i = 0; i < shapes_.size(); ++i)
    if (shapes_[i].closed) pending_.push_back({shapes_[i].name, {int(i)}, {false}});
}

// The name pre_process gives the edges between two materials (boundary group 0): a group of the
// user's by that name would be two groups under one name downstream.
constexpr const char* reserved_group_name = "interface";

void refuse_reserved_group_name(const std::string& group, const JsonCursor& where) {
  if (group == reserved_group_name)
    where.fail("boundary group name '" + group + "' is reserved for the edges between two materials; "
               "name this group (or the entity, when it has no group) otherwise");
}

void ProblemReader::assign_group(int e, const std::string& group, const JsonCursor& where) {
  refuse_reserved_group_name(group, where);
  if (!group_of_[e].empty() && group_of_[e] != group)
    where.fail(shapes_[e].label + " is in two boundary groups, '" + group_of_[e] + "' and '" + group + "'");
  group_of_[e] = group;
}

// Members of one entry of "groups": loop names (all their entities) or entity names.
void ProblemReader::read_group_members(const std::string& name, const JsonCursor& members) {
  for (std::size_t k = 0; k < members.size(); ++k) {
    const std::string member = members.at(k).string();
    bool found = false;
    for (const PendingLoop& loop : pending_)
      if (loop.name == member) {
        for (const int e : loop.entities) assign_group(e, name, members.at(k));
        found = true;
        break;
      }
    if (!found) {
      const auto it = entity_index_.find(member);
      if (it == entity_index_.end())
        members.at(k).fail("group '" + name + "': '" + member + "' is neither an entity nor a loop");
      assign_group(it->second, name, members.at(k));
    }
  }
}

// Entity "group" keys and the "groups" object (members are entities or loops); an entity in no
// group is a group of its own name.
void ProblemReader::assign_groups() {
  const JsonCursor entities = root_.at("entities");
  group_of_.assign(shapes_.size(), "");
  for (std::size_t i = 0; i < shapes_.size(); ++i)
    if (entities.at(i).has("group")) assign_group(int(i), entities.at(i).at("group").string(), entities.at(i).at("group"));
  if (root_.has("groups")) {
    const JsonCursor groups = root_.at("groups");
    if (!groups.value().is_object()) groups.fail("expected an object {\"group name\": [entity or loop names]}");
    for (const auto& [name, members_json] : groups.value().items()) {
      refuse_reserved_group_name(name, groups.at(name));
      group_names_.push_back(name);
      read_group_members(name, groups.at(name));
    }
  }
  for (const std::string& name : group_names_) add_group(name);
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    if (group_of_[i].empty()) {
      refuse_reserved_group_name(shapes_[i].name, entities.at(i));
      group_of_[i] = shapes_[i].name;
    }
    add_group(group_of_[i]);
  }
}

void ProblemReader::add_group(const std::string& name) {
  if (group_id_.count(name)) return;
  const int id = int(m_.groups.size()) + 1;
  group_id_[name] = id;
  m_.groups.push_back({id, name});
}

void ProblemReader::make_pieces_and_loops() {
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    EntityShape& s = shapes_[i];
    const std::size_t n = s.corner_vertex.size();
    for (std::size_t k = 0; k < s.curves.size(); ++k) {
      s.pieces.push_back(int(m_.pieces.size()));
      m_.pieces.push_back({s.curves[k], s.corner_vertex[k], s.corner_vertex[(k + 1) % n], int(i), group_id_[group_of_[i]]});
    }
  }
  for (const PendingLoop& p : pending_) {
    LoopRef loop;
    loop.name = p.name;
    for (std::size_t k = 0; k < p.entities.size(); ++k) {
      std::vector<int> pieces = shapes_[p.entities[k]].pieces;
      if (p.reversed[k]) std::reverse(pieces.begin(), pieces.end());
      for (const int piece : pieces) {
        loop.pieces.push_back(piece);
        loop.reversed.push_back(p.reversed[k]);
      }
    }
    loop_index_[loop.name] = int(m_.loops.size());
    m_.loops.push_back(std::move(loop));
    loop_entities_.push_back(p.entities);
  }
}

void ProblemReader::read_materials() {
  if (!root_.has("materials")) return;
  const JsonCursor materials = root_.at("materials");
  if (!materials.value().is_object()) materials.fail("expected an object {\"material name\": {c, k, omega, Ta}}");
  for (const auto& [name, value] : materials.value().items()) {
    sys_.materials.push_back(read_material(name, materials.at(name)));
    material_names_.insert(name);
  }
}

MaterialProps ProblemReader::read_material(const std::string& name, const JsonCursor& mc) const {
  const std::string label = "material '" + name + "'";
  MaterialProps props;
  props.id = int(sys_.materials.size()) + 1;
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
  return props;
}

std::string ProblemReader::material_list() const {
  std::string list;
  for (const auto& n : material_names_) list += (list.empty() ? "" : ", ") + n;
  return list.empty() ? std::string("none") : list;
}

void ProblemReader::require_material(const std::string& name, const JsonCursor& where, const std::string& who) const {
  if (!material_names_.count(name))
    where.fail(who + ": material '" + name + "' is not defined in \"materials\" (defined: " + material_list() + ")");
}

int ProblemReader::find_loop(const JsonCursor& where, const std::string& who) const {
  const std::string name = where.string();
  const auto it = loop_index_.find(name);
  if (it == loop_index_.end())
    where.fail(who + ": '" + name + "' is not a loop (declare it in \"loops\", or name a closed entity)");
  return it->second;
}

void ProblemReader::read_regions() {
  if (!root_.has("regions")) return;
  const JsonCursor regions = root_.at("regions");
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
      if (loop_entities_[loop].size() == 1) def.loop_entity = loop_entities_[loop][0];
      m_.seed_requests.push_back({loop, int(m_.regions.size())});
    } else {
      r.fail(label + ": give a \"loop\" or a \"seed\" point");
    }
    m_.regions.push_back(def);
  }
}

void ProblemReader::read_holes() {
  if (!root_.has("holes")) return;
  const JsonCursor holes = root_.at("holes");
  for (std::size_t i = 0; i < holes.size(); ++i) {
    const JsonCursor h = holes.at(i);
    if (h.value().is_string()) m_.seed_requests.push_back({find_loop(h, "hole"), -1});
    else if (h.has("loop")) m_.seed_requests.push_back({find_loop(h.at("loop"), "hole"), -1});
    else if (h.has("seed")) m_.holes.push_back(read_xy(h.at("seed")));
    else h.fail("a hole is a loop name, {\"loop\": name} or {\"seed\": [x, y]}");
  }
}

void ProblemReader::add_default_material() {
  m_.default_material =
      root_.string_or("default_material", material_names_.size() == 1 ? *material_names_.begin() : "default");
  if (material_names_.count(m_.default_material)) return;
  if (root_.has("default_material")) require_material(m_.default_material, root_.at("default_material"), "default_material");
  // Faces no region names take "default", with unit properties.
  MaterialProps props;
  props.id = int(sys_.materials.size()) + 1;
  props.name = m_.default_material;
  sys_.materials.push_back(props);
  material_names_.insert(props.name);
}

void ProblemReader::read_boundary_conditions() {
  sys_.groups = m_.groups;
  sys_.physics_resolution = m_.physics_resolution;
  if (!root_.has("boundary_conditions")) return;
  const JsonCursor bcs = root_.at("boundary_conditions");
  std::set<std::string> done;
  for (std::size_t i = 0; i < bcs.size(); ++i) sys_.boundary_conditions.push_back(read_boundary_condition(bcs.at(i), done));
}

BoundaryCondition ProblemReader::read_boundary_condition(const JsonCursor& b, std::set<std::string>& done) const {
  BoundaryCondition bc;
  bc.group_name = b.at("group").string();
  const std::string label = "boundary condition on group '" + bc.group_name + "'";
  if (!group_id_.count(bc.group_name)) {
    std::string list;
    for (const auto& g : m_.groups) list += (list.empty() ? "" : ", ") + g.name;
    b.at("group").fail(label + ": no such boundary group (groups: " + list + ")");
  }
  if (!done.insert(bc.group_name).second) b.fail(label + ": the group already has a boundary condition");
  bc.group = group_id_.at(bc.group_name);
  physics_json::read_bc_values(b, label, parse_scalar, bc);
  return bc;
}

void ProblemReader::read_sources() {
  if (!root_.has("sources")) return;
  const JsonCursor sources = root_.at("sources");
  for (std::size_t i = 0; i < sources.size(); ++i) sys_.sources.push_back(read_source(sources.at(i), i));
}

Source ProblemReader::read_source(const JsonCursor& s, std::size_t i) const {
  Source src;
  src.name = s.string_or("name", "source-" + std::to_string(i + 1));
  const std::string label = "source '" + src.name + "'";
  physics_json::read_source_values(s, label, parse_scalar, src);
  if (src.type == SourceType::area && !src.material.empty()) require_material(src.material, s.at("material"), label);
  if (src.type == SourceType::disc && !(src.radius > 0)) s.at("radius").fail(label + ": radius must be > 0");
  return src;
}

void ProblemReader::read_time() {
  if (root_.has("time")) sys_.time = physics_json::read_time(root_.at("time"), parse_scalar);
}

void ProblemReader::read_exact() {
  if (!root_.has("exact")) return;
  const ScalarExpr exact = parse_scalar(root_.at("exact"));
  sys_.exact = exact.expr;
}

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
  return ProblemReader(path, document).run();
}

}  // namespace offsetmesh::data_input
