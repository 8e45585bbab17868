#include "tools/data_input/contours_import.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "libcommon/number_text.hpp"

namespace offsetmesh::data_input {

namespace {

// True when the contour `hole` lies wholly outside `outer` (no vertex inside it, and `outer`
// not inside the hole): contours that cross are left to pre_process, which names the crossing.
bool lies_outside(const std::vector<Vec2>& hole, const std::vector<Vec2>& outer) {
  if (point_in_polygon(hole[0], outer)) return false;
  for (const Vec2& p : hole)
    if (point_in_polygon(p, outer)) return false;
  return !point_in_polygon(outer[0], hole);
}
// The distinct vertices of one contour, y flipped up; refuses a contour under 3 vertices, one that
// touches itself, and one of no area.
std::vector<Vec2> read_contour(const JsonCursor& contour, const std::string& path, const std::string& name) {
  std::vector<Vec2> points;
  for (std::size_t i = 0; i < contour.size(); ++i) {
    const JsonCursor pair = contour.at(i);
    if (pair.size() != 2) pair.fail("a contour point is [x, y]");
    const Vec2 p{pair.at(std::size_t(0)).number(), -pair.at(std::size_t(1)).number()};  // y down -> y up
    if (!points.empty() && points.back() == p) {
      log_verbose(path + ": " + name + ": repeated vertex " + point_text(p) + " dropped");
      continue;
    }
    points.push_back(p);
  }
  // The closing vertex may repeat the first.
  while (points.size() > 1 && points.back() == points.front()) points.pop_back();
  if (points.size() < 3)
    contour.fail(name + " has " + std::to_string(points.size()) + " distinct vertices; a contour needs at least 3");
  std::map<std::pair<double, double>, std::size_t> seen;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [it, inserted] = seen.try_emplace({points[i].x, points[i].y}, i);
    if (!inserted)
      contour.fail(name + ": vertex " + std::to_string(i) + " at (" + number_text(points[i].x) + ", " +
                   number_text(-points[i].y) + ") (pixel coordinates) repeats vertex " +
                   std::to_string(it->second) + "; a contour must not touch itself");
  }
  if (!(std::fabs(signed_area(points)) > 0)) contour.fail(name + " encloses no area (all its vertices are collinear)");
  return points;
}

// Adds contour c (oriented) as an entity, its group and its loop; a hole also as a hole request.
void add_contour(std::size_t c, const std::string& name, const std::vector<Vec2>& points, BoundaryModel& m) {
  const int entity = int(m.entities.size());
  m.entities.push_back(name);
  int group = 1;
  if (c > 0) {
    group = int(m.groups.size()) + 1;
    m.groups.push_back({group, "hole-" + std::to_string(c)});
  }
  const int first = int(m.vertices.size());
  m.vertices.insert(m.vertices.end(), points.begin(), points.end());
  LoopRef loop;
  loop.name = name;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int a = first + int(i), b = first + int((i + 1) % points.size());
    loop.pieces.push_back(int(m.pieces.size()));
    loop.reversed.push_back(false);
    m.pieces.push_back({std::make_shared<LineCurve>(m.vertices[a], m.vertices[b]), a, b, entity, group});
  }
  m.loops.push_back(loop);
  if (c > 0) m.seed_requests.push_back({int(m.loops.size()) - 1, -1});
}

}  // namespace

ContoursImport import_contours(const std::string& path, const Json& document) {
  ContoursImport result;
  BoundaryModel& m = result.model;
  m.source = path;
  const JsonCursor root(document, path);
  const std::size_t contour_count = root.size();
  require(contour_count > 0, path + ": the contours array is empty; the first contour is the outer boundary");

  m.groups.push_back({1, "outer"});
  std::vector<Vec2> outer;  // contour 0, y up
  for (std::size_t c = 0; c < contour_count; ++c) {
    const std::string name = c == 0 ? "contour 0 (outer)" : "contour " + std::to_string(c) + " (hole " + std::to_string(c) + ")";
    std::vector<Vec2> points = read_contour(root.at(c), path, name);
    const double area = signed_area(points);
    if (c == 0) outer = points;
    if (c > 0 && lies_outside(points, outer)) {
      // Not a hole of this domain: meshing it would add a region the user did not draw.
      log_warning(path + ": " + name + " lies outside contour 0 (outer): its first vertex at (" +
                  number_text(points[0].x) + ", " + number_text(-points[0].y) +
                  ") (pixel coordinates) is outside it; dropped");
      result.reversed.push_back(false);
      continue;
    }
    // Outer counter-clockwise, holes clockwise (in the y-up frame), whatever the file's order.
    const bool want_ccw = c == 0;
    const bool reversed = (area > 0) != want_ccw;
    if (reversed) std::reverse(points.begin(), points.end());
    result.reversed.push_back(reversed);
    add_contour(c, name, points, m);
  }
  RegionDef domain;
  domain.name = "domain";
  domain.material = "default";
  domain.loop_entity = 0;
  m.regions.push_back(domain);
  m.seed_requests.push_back({0, 0});

  result.system.groups = m.groups;
  result.system.materials.push_back({1, "default"});
  return result;
}

}  // namespace offsetmesh::data_input
