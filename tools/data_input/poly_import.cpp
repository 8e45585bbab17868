#include "tools/data_input/poly_import.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "libcommon/number_text.hpp"

namespace offsetmesh::data_input {

namespace {
// A vertex within this fraction of a segment's length from the segment (strictly between its
// ends) lies on it: a few thousand ulps, the rounding of coordinates written as decimals, far
// below any spacing a mesh could resolve.
constexpr double collinear_tolerance = 1e-12;

// Triangle's reading rules: blank lines and lines starting with '#' are skipped, '#' starts a
// comment anywhere, fields are separated by white space.
class PolyLines {
 public:
  PolyLines(std::string path, const std::string& text) : path_(std::move(path)) {
    std::istringstream in(text);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      std::istringstream fields(line);
      std::vector<std::string> tokens;
      for (std::string t; fields >> t;) tokens.push_back(t);
      if (!tokens.empty()) lines_.push_back({number, std::move(tokens)});
    }
  }
  bool at_end() const { return next_ >= lines_.size(); }
  // The next non-empty line; `what` names what was expected for the error message.
  const std::vector<std::string>& next(const std::string& what) {
    if (at_end()) throw InputError(path_ + ": unexpected end of file, expected " + what);
    current_line_ = lines_[next_].number;
    return lines_[next_++].tokens;
  }
  int line() const { return current_line_; }
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(path_ + ":" + std::to_string(current_line_) + ": " + message);
  }
  double number(const std::vector<std::string>& tokens, std::size_t i, const std::string& what) const {
    if (i >= tokens.size()) fail("missing " + what);
    const std::string& t = tokens[i];
    double v = 0;
    try {
      std::size_t used = 0;
      v = std::stod(t, &used);
      if (used != t.size()) throw std::invalid_argument(t);
    } catch (const std::exception&) {
      fail(what + " '" + t + "' is not a number");
    }
    if (!std::isfinite(v)) fail(what + " '" + t + "' is not finite");
    return v;
  }
  long integer(const std::vector<std::string>& tokens, std::size_t i, const std::string& what) const {
    const double v = number(tokens, i, what);
    if (v != std::floor(v) || std::fabs(v) > 2e9) fail(what + " '" + tokens[i] + "' is not an integer");
    return long(v);
  }

 private:
  struct Line { int number; std::vector<std::string> tokens; };
  std::string path_;
  std::vector<Line> lines_;
  std::size_t next_ = 0;
  int current_line_ = 0;
};

struct RawVertex { long number; Vec2 p; };

// The vertex section of a .poly or .node file: header then one line per vertex.
std::vector<RawVertex> read_vertices(PolyLines& lines, long count, const std::vector<std::string>& header) {
  const long dim = header.size() > 1 ? lines.integer(header, 1, "dimension") : 2;
  if (dim != 2) lines.fail("dimension is " + std::to_string(dim) + "; only 2D .poly files are meshed");
  const long attributes = header.size() > 2 ? lines.integer(header, 2, "attribute count") : 0;
  if (attributes < 0) lines.fail("negative attribute count");
  std::vector<RawVertex> vertices;
  for (long i = 0; i < count; ++i) {
    const auto& t = lines.next("vertex " + std::to_string(i + 1) + " of " + std::to_string(count));
    const long number = lines.integer(t, 0, "vertex number");
    vertices.push_back({number, {lines.number(t, 1, "x of vertex " + t[0]), lines.number(t, 2, "y of vertex " + t[0])}});
  }
  return vertices;
}

struct RawSegment { long number; int a, b; long marker; };

// The vertex section, here or in the .node file beside the .poly.
std::vector<RawVertex> read_poly_vertices(PolyLines& lines, const std::string& path) {
  const auto& header = lines.next("the vertex header '<#vertices> 2 <#attributes> <#markers>'");
  const long count = lines.integer(header, 0, "vertex count");
  if (count < 0) lines.fail("negative vertex count");
  std::vector<RawVertex> raw;
  if (count > 0) {
    raw = read_vertices(lines, count, header);
  } else {
    const std::string node_path = std::filesystem::path(path).replace_extension(".node").string();
    if (!std::filesystem::exists(node_path))
      lines.fail("the vertex section is empty, so the vertices belong in " + node_path + ", which does not exist");
    PolyLines node_lines(node_path, read_file_text(node_path));
    const auto& node_header = node_lines.next("the vertex header of the .node file");
    const long node_count = node_lines.integer(node_header, 0, "vertex count");
    raw = read_vertices(node_lines, node_count, node_header);
  }
  if (raw.size() < 3) throw InputError(path + ": " + std::to_string(raw.size()) + " vertices; a domain needs at least 3");
  // Triangle numbers vertices from the first one's number (0 or 1), consecutively.
  const long first = raw[0].number;
  if (first != 0 && first != 1)
    throw InputError(path + ": the first vertex is numbered " + std::to_string(first) + "; Triangle numbers from 0 or 1");
  return raw;
}

// Coincident vertices are merged (Triangle discards duplicates too); returns the model vertex of
// each raw vertex.
std::vector<int> merge_vertices(const std::vector<RawVertex>& raw, const std::string& path, BoundaryModel& m) {
  const long first = raw[0].number;
  std::map<std::pair<double, double>, int> by_position;
  std::vector<int> vertex_of(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i].number != first + long(i))
      throw InputError(path + ": vertex " + std::to_string(raw[i].number) + " is out of sequence (expected " +
                       std::to_string(first + long(i)) + ")");
    const auto [it, inserted] = by_position.try_emplace({raw[i].p.x, raw[i].p.y}, int(m.vertices.size()));
    if (inserted) m.vertices.push_back(raw[i].p);
    else log_warning(path + ": vertex " + std::to_string(raw[i].number) + " at " + point_text(raw[i].p) +
                     " duplicates an earlier vertex; merged");
    vertex_of[i] = it->second;
  }
  return vertex_of;
}

// Segments with boundary markers; a repeated segment is dropped.
std::vector<RawSegment> read_segments(PolyLines& lines, const std::string& path, const std::vector<RawVertex>& raw,
                                      const std::vector<int>& vertex_of, const BoundaryModel& m) {
  const long first = raw[0].number;
  const auto& seg_header = lines.next("the segment header '<#segments> <#markers>'");
  const long segment_count = lines.integer(seg_header, 0, "segment count");
  const bool seg_markers = seg_header.size() > 1 && lines.integer(seg_header, 1, "segment marker count") != 0;
  std::vector<RawSegment> segments;
  std::set<std::pair<int, int>> seen_segments;
  for (long i = 0; i < segment_count; ++i) {
    const auto& t = lines.next("segment " + std::to_string(i + 1) + " of " + std::to_string(segment_count));
    const long number = lines.integer(t, 0, "segment number");
    const std::string name = "segment " + t[0];
    long ends[2];
    for (int e = 0; e < 2; ++e) {
      ends[e] = lines.integer(t, 1 + e, std::string(e ? "end" : "start") + " vertex of " + name);
      if (ends[e] < first || ends[e] >= first + long(raw.size()))
        lines.fail(name + ": vertex " + std::to_string(ends[e]) + " does not exist (vertices are numbered " +
                   std::to_string(first) + ".." + std::to_string(first + long(raw.size()) - 1) + ")");
    }
    const int a = vertex_of[ends[0] - first], b = vertex_of[ends[1] - first];
    if (a == b)
      lines.fail(name + ": zero-length segment at " + point_text(m.vertices[a]) + " (both ends are the same point)");
    const long marker = seg_markers && t.size() > 3 ? lines.integer(t, 3, "boundary marker of " + name) : 0;
    if (!seen_segments.insert({std::min(a, b), std::max(a, b)}).second) {
      log_warning(path + ": " + name + " repeats an earlier segment; ignored");
      continue;
    }
    segments.push_back({number, a, b, marker});
  }
  return segments;
}

// The vertices strictly inside segment s (within collinear_tolerance of it), by their parameter
// along it; `by_x` is the vertices sorted by x.
std::vector<std::pair<double, int>> vertices_on_segment(const RawSegment& s, const std::vector<int>& by_x,
                                                        const BoundaryModel& m) {
  const Vec2 a = m.vertices[s.a], b = m.vertices[s.b], ab = b - a;
  const double len2 = dot(ab, ab);
  std::vector<std::pair<double, int>> inner;  // (parameter along s, vertex)
  const auto lo = std::lower_bound(by_x.begin(), by_x.end(), std::min(a.x, b.x),
                                   [&](int v, double x) { return m.vertices[v].x < x; });
  for (auto it = lo; it != by_x.end() && m.vertices[*it].x <= std::max(a.x, b.x); ++it) {
    const int v = *it;
    if (v == s.a || v == s.b) continue;
    const Vec2 p = m.vertices[v];
    const double t = dot(p - a, ab) / len2;
    if (!(t > 0 && t < 1)) continue;
    if (std::fabs(orient2d(a, b, p)) > collinear_tolerance * len2) continue;  // |cross| <= tol |ab|^2: distance <= tol |ab|
    inner.emplace_back(t, v);
  }
  std::sort(inner.begin(), inner.end());
  return inner;
}

// As Triangle: a segment through a vertex is split there, so collinear segments that overlap
// share the overlap once (the later one's copy is dropped) instead of running over each other.
void split_at_vertices(std::vector<RawSegment>& segments, const std::string& path, const BoundaryModel& m) {
  std::vector<int> by_x(m.vertices.size());
  for (std::size_t v = 0; v < by_x.size(); ++v) by_x[v] = int(v);
  std::sort(by_x.begin(), by_x.end(), [&](int u, int v) { return m.vertices[u].x < m.vertices[v].x; });
  std::set<std::pair<int, int>> kept;
  std::vector<RawSegment> split;
  split.reserve(segments.size());
  for (const RawSegment& s : segments) {
    std::vector<std::pair<double, int>> inner = vertices_on_segment(s, by_x, m);
    if (!inner.empty()) {
      std::string through;
      for (std::size_t i = 0; i < inner.size() && i < 3; ++i)
        through += (i ? ", " : "") + point_text(m.vertices[inner[i].second]);
      if (inner.size() > 3) through += " and " + std::to_string(inner.size() - 3) + " more";
      log_warning(path + ": segment " + std::to_string(s.number) + " passes through the vertices at " + through +
                  "; split there, as Triangle does");
    }
    int from = s.a;
    inner.emplace_back(1.0, s.b);
    for (const auto& [t, v] : inner) {
      if (kept.insert({std::min(from, v), std::max(from, v)}).second)
        split.push_back({s.number, from, v, s.marker});
      else
        log_warning(path + ": segment " + std::to_string(s.number) + " overlaps another segment from " +
                    point_text(m.vertices[from]) + " to " + point_text(m.vertices[v]) + "; merged, as Triangle does");
      from = v;
    }
  }
  segments.swap(split);
}

void read_holes(PolyLines& lines, BoundaryModel& m) {
  if (lines.at_end()) return;
  const long hole_count = lines.integer(lines.next("the hole count"), 0, "hole count");
  for (long i = 0; i < hole_count; ++i) {
    const auto& t = lines.next("hole " + std::to_string(i + 1) + " of " + std::to_string(hole_count));
    m.holes.push_back({lines.number(t, 1, "x of hole " + t[0]), lines.number(t, 2, "y of hole " + t[0])});
  }
}

// The optional regional attributes and area constraints; returns the materials they name.
std::set<std::string> read_regions(PolyLines& lines, BoundaryModel& m) {
  std::set<std::string> attribute_materials;
  if (lines.at_end()) return attribute_materials;
  const long region_count = lines.integer(lines.next("the regional attribute count"), 0, "region count");
  for (long i = 0; i < region_count; ++i) {
    const auto& t = lines.next("region " + std::to_string(i + 1) + " of " + std::to_string(region_count));
    const std::string name = "region " + t[0];
    RegionDef region;
    region.name = "region-" + t[0];
    region.seed = Vec2{lines.number(t, 1, "x of " + name), lines.number(t, 2, "y of " + name)};
    if (t.size() < 4) lines.fail(name + " has no regional attribute or area constraint");
    const double attribute = lines.number(t, 3, "attribute of " + name);
    // As Triangle: a single value after the coordinates is both the attribute and the area bound.
    const double area = t.size() > 4 ? lines.number(t, 4, "area constraint of " + name) : attribute;
    region.material = "attr-" + number_text(attribute);
    if (area > 0) region.max_size = std::sqrt(4.0 * area / std::sqrt(3.0));
    attribute_materials.insert(region.material);
    m.regions.push_back(region);
  }
  return attribute_materials;
}

// Pieces, groups (one per marker) and entities; vertices on no segment are fixed nodes.
void add_pieces(const std::vector<RawSegment>& segments, BoundaryModel& m) {
  std::map<long, int> group_of_marker;
  for (const RawSegment& s : segments) group_of_marker.emplace(s.marker, 0);
  for (auto& [marker, id] : group_of_marker) {
    id = int(m.groups.size()) + 1;
    m.groups.push_back({id, "marker-" + std::to_string(marker)});
  }
  std::vector<bool> on_segment(m.vertices.size(), false);
  for (const RawSegment& s : segments) {
    Piece piece;
    piece.curve = std::make_shared<LineCurve>(m.vertices[s.a], m.vertices[s.b]);
    piece.start = s.a;
    piece.end = s.b;
    piece.entity = int(m.entities.size());
    piece.group = group_of_marker.at(s.marker);
    m.entities.push_back("poly segment " + std::to_string(s.number));
    m.pieces.push_back(piece);
    on_segment[s.a] = on_segment[s.b] = true;
  }
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (!on_segment[v]) m.fixed_vertices.push_back(int(v));
}

// The system: one material per regional attribute, "default" for faces no region names.
SystemFile poly_system(const BoundaryModel& m, const std::set<std::string>& attribute_materials) {
  SystemFile sys;
  sys.groups = m.groups;
  sys.materials.push_back({1, "default"});
  for (const std::string& name : attribute_materials) {
    MaterialProps props;
    props.id = int(sys.materials.size()) + 1;
    props.name = name;
    sys.materials.push_back(props);
  }
  return sys;
}

}  // namespace

PolyImport import_poly(const std::string& path, const std::string& text) {
  PolyImport result;
  BoundaryModel& m = result.model;
  m.source = path;
  PolyLines lines(path, text);
  const std::vector<RawVertex> raw = read_poly_vertices(lines, path);   // 1. vertices
  const std::vector<int> vertex_of = merge_vertices(raw, path, m);
  std::vector<RawSegment> segments = read_segments(lines, path, raw, vertex_of, m);  // 2. segments
  split_at_vertices(segments, path, m);
  read_holes(lines, m);                                                 // 3. holes, regions
  const std::set<std::string> attribute_materials = read_regions(lines, m);
  add_pieces(segments, m);                                              // 4. pieces and groups
  result.system = poly_system(m, attribute_materials);                  // 5. the system
  return result;
}

PolyImport import_poly_file(const std::string& path) { return import_poly(path, read_file_text(path)); }

}  // namespace offsetmesh::data_input
