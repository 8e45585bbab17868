#include "tools/data_input/imported_loops.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <unordered_map>

#include <boost/function_output_iterator.hpp>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include "libcommon/error.hpp"

namespace offsetmesh::data_input {

ParametricCurve::ParametricCurve(std::function<Vec2(double)> eval, double t0, double t1, int samples)
    : eval_(std::move(eval)) {
  samples = std::max(samples, 2);
  params_.reserve(samples + 1);
  lengths_.reserve(samples + 1);
  samples_.reserve(samples + 1);
  for (int i = 0; i <= samples; ++i) {
    const double t = t0 + (t1 - t0) * double(i) / samples;
    const Vec2 p = eval_(t);
    lengths_.push_back(i == 0 ? 0.0 : lengths_.back() + distance(samples_.back(), p));
    params_.push_back(t);
    samples_.push_back(p);
  }
}

Vec2 ParametricCurve::point_at(double s) const {
  if (s <= 0) return samples_.front();
  if (s >= lengths_.back()) return samples_.back();
  const auto it = std::upper_bound(lengths_.begin(), lengths_.end(), s);
  const std::size_t i = std::size_t(it - lengths_.begin());  // lengths_[i-1] <= s < lengths_[i]
  const double span = lengths_[i] - lengths_[i - 1];
  const double f = span > 0 ? (s - lengths_[i - 1]) / span : 0.0;
  return eval_(params_[i - 1] + f * (params_[i] - params_[i - 1]));
}

namespace {

std::string point_text(Vec2 p) { return "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")"; }

// Clusters points closer than `tolerance` with a hash grid of cell `tolerance` (3x3 neighbourhood).
class EndClusters {
 public:
  explicit EndClusters(double tolerance) : tolerance_(tolerance) {}
  int add(Vec2 p) {
    const long long cx = std::llround(std::floor(p.x / tolerance_)), cy = std::llround(std::floor(p.y / tolerance_));
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy) {
        const auto it = grid_.find(key(cx + dx, cy + dy));
        if (it == grid_.end()) continue;
        for (int c : it->second)
          if (distance(centres_[c], p) <= tolerance_) return c;
      }
    const int id = int(centres_.size());
    centres_.push_back(p);
    grid_[key(cx, cy)].push_back(id);
    return id;
  }
  std::size_t size() const { return centres_.size(); }

 private:
  static long long key(long long x, long long y) { return x * 73856093LL ^ y * 19349663LL; }
  double tolerance_;
  std::vector<Vec2> centres_;
  std::unordered_map<long long, std::vector<int>> grid_;
};

std::vector<Vec2> loop_polygon(const ImportedLoop& loop) {
  constexpr int samples_per_curve = 32;  // enough to decide nesting of disjoint loops
  std::vector<Vec2> polygon;
  for (const ImportedPiece& piece : loop) {
    const int n = piece.curve->is_straight() ? 1 : samples_per_curve;
    const double length = piece.curve->length();
    for (int i = 0; i < n; ++i) polygon.push_back(piece.curve->point_at(length * double(i) / n));
  }
  return polygon;
}

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using LoopPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using LoopBox = bg::model::box<LoopPoint>;

// The polygon's bounding box, widened by a few units in the last place so that no rounding in
// point_in_polygon's crossing test can put a point it counts as inside outside the box.
LoopBox loop_box(const std::vector<Vec2>& polygon) {
  Vec2 lo = polygon.front(), hi = polygon.front();
  for (const Vec2 q : polygon) {
    lo = {std::fmin(lo.x, q.x), std::fmin(lo.y, q.y)};
    hi = {std::fmax(hi.x, q.x), std::fmax(hi.y, q.y)};
  }
  const double pad = 1e-12 * std::fmax(std::fmax(std::fabs(lo.x), std::fabs(hi.x)), std::fmax(std::fabs(lo.y), std::fabs(hi.y))) +
                     1e-12 * std::fmax(hi.x - lo.x, hi.y - lo.y);
  return LoopBox(LoopPoint(lo.x - pad, lo.y - pad), LoopPoint(hi.x + pad, hi.y + pad));
}

}  // namespace

std::vector<ImportedLoop> chain_loops(const std::string& path, std::vector<ImportedPiece> pieces, double tolerance) {
  require(!pieces.empty(), path + ": no curves found; expected closed loops of planar curves");
  EndClusters clusters(tolerance);
  std::vector<std::array<int, 2>> ends(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const double length = pieces[i].curve->length();
    require(length > tolerance, path + ": " + pieces[i].entity + " is shorter than the joining tolerance " +
                                    std::to_string(tolerance));
    ends[i] = {clusters.add(pieces[i].curve->point_at(0)), clusters.add(pieces[i].curve->point_at(length))};
  }
  std::vector<std::vector<int>> at(clusters.size());  // piece ids at each cluster
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    at[ends[i][0]].push_back(int(i));
    at[ends[i][1]].push_back(int(i));
  }
  for (std::size_t c = 0; c < at.size(); ++c) {
    const int p = at[c].front();
    const Vec2 where = ends[p][0] == int(c) ? pieces[p].curve->point_at(0) : pieces[p].curve->point_at(pieces[p].curve->length());
    if (at[c].size() == 1)
      throw InputError(path + ": " + pieces[p].entity + " ends at " + point_text(where) +
                       " where no other curve starts: the boundary is open (close the contour, or join the ends within " +
                       std::to_string(tolerance) + ")");
    if (at[c].size() > 2)
      throw InputError(path + ": " + std::to_string(at[c].size()) + " curve ends meet at " + point_text(where) + " (" +
                       pieces[p].entity + " among them): a loop boundary may not branch");
  }
  std::vector<bool> used(pieces.size(), false);
  std::vector<ImportedLoop> loops;
  for (std::size_t first = 0; first < pieces.size(); ++first) {
    if (used[first]) continue;
    ImportedLoop loop;
    int piece = int(first), from = ends[first][0];
    while (!used[piece]) {
      used[piece] = true;
      ImportedPiece p = pieces[piece];
      int to = ends[piece][1];
      if (ends[piece][0] != from) {
        p.curve = std::make_shared<ReversedCurve>(p.curve);
        to = ends[piece][0];
      }
      loop.push_back(p);
      const auto& here = at[to];
      piece = here[0] == piece ? here[1] : here[0];
      if (here[0] == here[1]) break;  // a closed single curve
      from = to;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

namespace {

// The loops as polygons with their signed areas, and how they nest.
struct LoopNesting {
  std::vector<std::vector<Vec2>> polygons;
  std::vector<double> areas;
  std::vector<int> parent;            // the smallest loop containing this one, -1 at the top
  std::vector<int> depth, winding;    // counted over this loop and its ancestors
};

// parent: the smallest loop containing this one (loops do not cross: a sample point decides; among
// loops of equal area the first). Only loops whose bounding box holds the sample point can contain it.
std::vector<int> loop_parents(const std::vector<std::vector<Vec2>>& polygons, const std::vector<double>& areas) {
  const std::size_t n = polygons.size();
  std::vector<std::pair<LoopBox, int>> boxes;
  boxes.reserve(n);
  for (std::size_t j = 0; j < n; ++j) boxes.push_back({loop_box(polygons[j]), int(j)});
  const bgi::rtree<std::pair<LoopBox, int>, bgi::rstar<16>> tree(boxes.begin(), boxes.end());
  std::vector<int> parent(n, -1);
  std::vector<int> candidates;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = polygons[i].front();
    candidates.clear();
    tree.query(bgi::intersects(LoopPoint(p.x, p.y)),
               boost::make_function_output_iterator([&](const std::pair<LoopBox, int>& v) { candidates.push_back(v.second); }));
    std::sort(candidates.begin(), candidates.end());
    for (const int j : candidates) {
      if (j == int(i) || std::fabs(areas[j]) <= std::fabs(areas[i])) continue;
      if (parent[i] >= 0 && std::fabs(areas[j]) >= std::fabs(areas[parent[i]])) continue;
      if (point_in_polygon(p, polygons[j])) parent[i] = j;
    }
  }
  return parent;
}

LoopNesting nest_loops(const std::string& path, const std::vector<ImportedLoop>& loops) {
  const std::size_t n = loops.size();
  LoopNesting nest;
  nest.polygons.resize(n);
  nest.areas.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    nest.polygons[i] = loop_polygon(loops[i]);
    nest.areas[i] = signed_area(nest.polygons[i]);
    require(std::fabs(nest.areas[i]) > 0, path + ": the loop through " + loops[i].front().entity + " encloses no area");
  }
  nest.parent = loop_parents(nest.polygons, nest.areas);
  nest.depth.assign(n, 0);
  nest.winding.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = int(i); k >= 0; k = nest.parent[k]) {
      ++nest.depth[i];
      nest.winding[i] += nest.areas[k] > 0 ? 1 : -1;
    }
  return nest;
}

// Adds one loop that bounds the filled set, material on its left, with a region when its inside
// is filled (else a hole).
void add_boundary_loop(ImportedLoop loop, bool reverse, bool inside, bool outside, BoundaryModel& m,
                       std::map<std::string, int>& group_ids) {
  auto group_id = [&](const std::string& name) {
    const auto [it, inserted] = group_ids.try_emplace(name, int(m.groups.size()) + 1);
    if (inserted) m.groups.push_back({it->second, name});
    return it->second;
  };
  if (reverse) {
    std::reverse(loop.begin(), loop.end());
    for (ImportedPiece& p : loop) p.curve = std::make_shared<ReversedCurve>(p.curve);
  }
  const int first_vertex = int(m.vertices.size());
  for (const ImportedPiece& p : loop) m.vertices.push_back(p.curve->point_at(0));
  LoopRef ref;
  ref.name = "loop through " + loop.front().entity;
  const int first_entity = int(m.entities.size());
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const int entity = int(m.entities.size());
    m.entities.push_back(loop[k].entity);
    const int group = group_id(!loop[k].group.empty() ? loop[k].group : outside ? "holes" : "outer");
    const int a = first_vertex + int(k), b = first_vertex + int((k + 1) % loop.size());
    ref.pieces.push_back(int(m.pieces.size()));
    ref.reversed.push_back(false);
    m.pieces.push_back({loop[k].curve, a, b, entity, group});
  }
  const int loop_index = int(m.loops.size());
  m.loops.push_back(ref);
  if (inside) {
    RegionDef region;
    region.name = "region-" + std::to_string(m.regions.size() + 1);
    region.material = "default";
    region.loop_entity = first_entity;
    m.seed_requests.push_back({loop_index, int(m.regions.size())});
    m.regions.push_back(region);
  } else {
    m.seed_requests.push_back({loop_index, -1});
  }
}

}  // namespace

BoundaryModel build_loop_model(const std::string& path, const std::vector<ImportedLoop>& loops, FillRule rule) {
  require(!loops.empty(), path + ": no closed loops found");
  const LoopNesting nest = nest_loops(path, loops);
  auto filled_inside = [&](int i) { return rule == FillRule::evenodd ? nest.depth[i] % 2 == 1 : nest.winding[i] != 0; };
  BoundaryModel m;
  m.source = path;
  std::map<std::string, int> group_ids;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const bool inside = filled_inside(int(i));
    const bool outside = nest.parent[i] >= 0 && filled_inside(nest.parent[i]);
    if (inside == outside) continue;  // not a boundary of the filled set
    const bool reverse = (nest.areas[i] > 0) != inside;  // material on the left
    add_boundary_loop(loops[i], reverse, inside, outside, m, group_ids);
  }
  require(!m.regions.empty(), path + ": no filled region: every loop encloses empty space under the fill rule");
  return m;
}

LoopImport loop_import(BoundaryModel model) {
  LoopImport result;
  result.system.groups = model.groups;
  result.system.materials.push_back({1, "default"});
  result.model = std::move(model);
  return result;
}

}  // namespace offsetmesh::data_input
