// Every case in ../shared/cases (7 Triangle .poly files, 28 archive polygons) through the data_input
// and pre_process executables at boundary resolutions 50 and 85. Per case:
//  - the region loops reproduce the geometry's segments: each one appears once per adjacent
//    region as a loop segment (once on the boundary, twice on an interface, never outside the
//    domain), and segments with the domain on both sides of the same face appear once as a slit;
//    "the domain" is computed independently of pre_process, the way `triangle -p` finds it: a CGAL
//    constrained Delaunay triangulation of the segments, flood-filled from the convex hull and
//    from every hole point, the remaining triangles split into faces by the segments;
//  - the region areas add up to the domain area to 1e-12 relative (contours: outer area minus hole
//    areas from the raw file; .poly: the sum of the domain triangles);
//  - every gap is at least gap_spacings (2.5) boundary spacings wide, with data_input's feature-size rule
//    (tools/data_input/feature_size.hpp): a boundary point p and a boundary segment of the same
//    region at distance d whose shortest path along the boundary graph is longer than
//    path_ratio * d (a gap, not the same feature bending) satisfy d >= 2.5 * min(spacing of p and
//    of the segment's ends), unless that spacing sits at data_input's floor (0.1 h0 across a sharp
//    wedge, whose sides meet within the path cutoff; 0.01 h0 otherwise), where no spacing fits;
//    the count of such floor gaps goes into the test log.
#include <gtest/gtest.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <map>
#include <optional>
#include <queue>
#include <set>
#include <sstream>

#include "formats/boundary_file.hpp"
#include "formats/geometry_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/pre_process/face_extraction.hpp"
#include "formats/region_index_file.hpp"
#include "libcommon/segment_grid.hpp"

namespace offsetmesh {
namespace {

namespace fs = std::filesystem;

constexpr double area_tolerance = 1e-12;  // relative: the regions tile the domain to rounding
// data_input's FeatureSizeOptions::gap_spacings (its --gap-spacings default). It also sets the path
// cutoff below (path_ratio * gap_spacings * h0) that tells a wedge at the 0.1 h0 floor from separate
// features at 0.01 h0: left at 2.0 while data_input used 2.5, points at the wedge floor whose path
// lay between 5 and 6.25 h0 read as unexempted gaps below 2 spacings (matisse-blue, la).
constexpr double gap_spacings = 2.5;
constexpr double path_ratio = 2.5;        // data_input FeatureSizeOptions::path_ratio
constexpr double wedge_floor_ratio = 0.1;  // data_input FeatureSizeOptions::wedge_min_spacing_ratio
constexpr double floor_ratio = 0.01;       // data_input FeatureSizeOptions::min_spacing_ratio
constexpr double floor_tolerance = 1.05;   // a spacing within 5% of the floor counts as at the floor
// Gaps must reach this fraction of gap_spacings spacings (rounding only); the narrowest gap that falls
// short of it, if any, goes into the test log as narrowest_gap_in_spacings.
constexpr double gap_fraction_required = 1.0 - 1e-9;

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel, CGAL::Triangulation_face_base_with_info_2<int, Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<CGAL::Triangulation_vertex_base_2<Kernel>, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;

constexpr int label_unknown = -1, label_outside = 0, label_hole = -3;

struct SharedCase {
  std::string input;
  int resolution;
};
void PrintTo(const SharedCase& c, std::ostream* os) { *os << c.input << " @" << c.resolution; }

std::vector<SharedCase> all_cases() {
  std::vector<SharedCase> cases;
  const fs::path shared = fs::path(test::source_dir()).parent_path() / "shared" / "cases";
  if (!fs::is_directory(shared)) return {{"", 0}};  // fails in the test: never skipped
  std::vector<std::string> inputs;
  for (const char* sub : {"triangle-poly", "polygon-archive"})
    for (const auto& entry : fs::directory_iterator(shared / sub))
      if (entry.path().extension() == ".poly" || entry.path().extension() == ".json") inputs.push_back(entry.path().string());
  std::sort(inputs.begin(), inputs.end());
  for (const std::string& in : inputs)
    for (int r : {50, 85}) cases.push_back({in, r});
  return cases;
}

std::string case_name(const testing::TestParamInfo<SharedCase>& info) {
  if (info.param.input.empty()) return "shared_cases_missing";
  std::string s = fs::path(info.param.input).stem().string() + "_" + std::to_string(info.param.resolution);
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

double neumaier_sum(const std::vector<double>& terms) {
  double sum = 0, c = 0;
  for (double t : terms) {
    const double s = sum + t;
    c += std::fabs(sum) >= std::fabs(t) ? (sum - s) + t : (t - s) + sum;
    sum = s;
  }
  return sum + c;
}

// Area of the contours file: outer minus holes, orientation detected per contour.
double contours_area(const std::string& path) {
  const Json doc = read_json_file(path);
  std::vector<double> terms;
  for (std::size_t c = 0; c < doc.size(); ++c) {
    std::vector<Vec2> polygon;
    for (const auto& p : doc[c]) polygon.push_back({p[0].get<double>(), p[1].get<double>()});
    if (polygon.size() > 1 && polygon.front() == polygon.back()) polygon.pop_back();
    const double a = std::fabs(signed_area(polygon));
    terms.push_back(c == 0 ? a : -a);
  }
  return neumaier_sum(terms);
}

// The domain as Triangle's -p finds it, on a CDT of the geometry's segments.
struct ReferenceDomain {
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> vertex;  // per geometry point
  double area = 0;
  int faces = 0;                           // connected domain components between segments
};

void flood(Cdt& cdt, Cdt::Face_handle start, int label) {
  std::deque<Cdt::Face_handle> queue{start};
  start->info() = label;
  while (!queue.empty()) {
    const Cdt::Face_handle f = queue.front();
    queue.pop_front();
    for (int i = 0; i < 3; ++i) {
      const Cdt::Face_handle n = f->neighbor(i);
      if (n->info() != label_unknown || cdt.is_constrained({f, i})) continue;
      n->info() = label;
      queue.push_back(n);
    }
  }
}

void build_reference(const GeometryFile& g, ReferenceDomain& ref) {
  Cdt& cdt = ref.cdt;
  for (const Vec2& p : g.points) ref.vertex.push_back(cdt.insert(Kernel::Point_2(p.x, p.y)));
  for (const GeometrySegment& s : g.segments) cdt.insert_constraint(ref.vertex[s.a], ref.vertex[s.b]);
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = label_unknown;
  // Eaten from the convex hull inward, then outward from every hole point.
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
    if (cdt.is_infinite(f) && f->info() == label_unknown) flood(cdt, f, label_outside);
  for (const Vec2& h : g.holes) {
    const Cdt::Face_handle f = cdt.locate(Kernel::Point_2(h.x, h.y));
    if (f != nullptr && !cdt.is_infinite(f) && f->info() == label_unknown) flood(cdt, f, label_hole);
  }
  std::vector<double> areas;
  int next_label = 1;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() == label_unknown) flood(cdt, f, next_label++);
    if (f->info() >= 1) areas.push_back(std::fabs(CGAL::area(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point())));
  }
  ref.faces = next_label - 1;
  ref.area = neumaier_sum(areas);
}

// Shortest paths along the geometry's segment graph from one point, up to a cutoff (Dijkstra).
class BoundaryPaths {
 public:
  explicit BoundaryPaths(const GeometryFile& g) : g_(g), adjacent_(g.points.size()) {
    for (const GeometrySegment& s : g.segments) {
      adjacent_[s.a].push_back(s.b);
      adjacent_[s.b].push_back(s.a);
    }
  }
  // Distances from `from` to the points reachable within `cutoff`.
  std::map<long, double> from(long start, double cutoff) const {
    std::map<long, double> dist{{start, 0.0}};
    std::priority_queue<std::pair<double, long>, std::vector<std::pair<double, long>>, std::greater<>> queue;
    queue.push({0.0, start});
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > dist[v]) continue;
      for (int w : adjacent_[v]) {
        const double nd = d + distance(g_.points[v], g_.points[w]);
        if (nd > cutoff) continue;
        auto it = dist.find(w);
        if (it == dist.end() || nd < it->second) {
          dist[w] = nd;
          queue.push({nd, w});
        }
      }
    }
    return dist;
  }

 private:
  const GeometryFile& g_;
  std::vector<std::vector<int>> adjacent_;
};

struct GapResult {
  double worst_ratio = INFINITY;  // smallest d / (2 spacing) over the gaps not at the floor
  int at_floor = 0;               // gaps narrower than gap_spacings spacings where the spacing is at the floor
  std::string where;
};

// The region's boundary segments (loops and slits) against each of its boundary points.
GapResult narrowest_gap(const BoundaryFile& r, const GeometryFile& g, const BoundaryPaths& paths) {
  struct Seg { long a, b; };
  std::vector<Seg> segs;
  for (const BoundaryLoop& l : r.loops)
    for (std::size_t i = 0; i < l.point_ids.size(); ++i) segs.push_back({l.point_ids[i], l.point_ids[(i + 1) % l.point_ids.size()]});
  for (const BoundarySlit& s : r.slits)
    for (std::size_t i = 0; i + 1 < s.point_ids.size(); ++i) segs.push_back({s.point_ids[i], s.point_ids[i + 1]});
  std::vector<std::pair<int, int>> pairs;
  std::set<long> point_ids;
  for (const Seg& s : segs) {
    pairs.emplace_back(static_cast<int>(s.a), static_cast<int>(s.b));
    point_ids.insert(s.a);
    point_ids.insert(s.b);
  }
  const SegmentGrid grid(g.points, pairs);
  const double connected_cutoff = path_ratio * gap_spacings * g.h0;  // data_input's path search radius
  GapResult result;
  for (long p : point_ids) {
    const Vec2 P = g.points[p];
    const double reach = gap_spacings * g.spacing[p];
    std::optional<std::map<long, double>> dist;
    std::set<int> seen;
    grid.for_each_in_box(P - Vec2(reach, reach), P + Vec2(reach, reach), [&](int k) {
      if (!seen.insert(k).second) return;
      const Seg& s = segs[k];
      const Vec2 A = g.points[s.a], B = g.points[s.b];
      const double d = point_segment_distance(P, A, B);
      const double spacing = std::min({g.spacing[p], g.spacing[s.a], g.spacing[s.b]});
      if (d >= gap_spacings * spacing * (1 - 1e-9)) return;
      if (!dist) dist = paths.from(p, connected_cutoff);
      const Vec2 ab = B - A;
      const double t = std::clamp(dot(P - A, ab) / dot(ab, ab), 0.0, 1.0);
      double path = INFINITY;
      if (auto it = dist->find(s.a); it != dist->end()) path = std::min(path, it->second + t * norm(ab));
      if (auto it = dist->find(s.b); it != dist->end()) path = std::min(path, it->second + (1 - t) * norm(ab));
      if (path <= path_ratio * d * (1 + 1e-9)) return;  // the same feature bending
      const double floor = (std::isfinite(path) ? wedge_floor_ratio : floor_ratio) * g.h0;
      if (spacing <= floor_tolerance * floor) {
        ++result.at_floor;
        return;
      }
      const double ratio = d / (gap_spacings * spacing);
      if (ratio < result.worst_ratio) {
        result.worst_ratio = ratio;
        std::ostringstream w;
        w << "point " << p << " (" << P.x << ", " << P.y << ") spacing " << g.spacing[p] << " at distance " << d
          << " from segment " << s.a << "-" << s.b << " (" << A.x << ", " << A.y << ")-(" << B.x << ", " << B.y
          << "), path along the boundary " << path << ", h0 " << g.h0;
        result.where = w.str();
      }
    });
  }
  return result;
}

class PreProcessSharedCases : public testing::TestWithParam<SharedCase> {};

TEST_P(PreProcessSharedCases, RegionsReproduceTheDomain) {
  const SharedCase c = GetParam();
  ASSERT_FALSE(c.input.empty()) << test::shared_cases_dir();  // throws: ../shared/cases missing
  const std::string name = case_name({c, 0});
  const std::string w = test::scratch_dir("PreProcessSharedCases." + name);
  ASSERT_EQ(test::run_command(test::tool("data_input") + " '" + c.input + "' -o " + w + " --boundary-resolution " +
                                  std::to_string(c.resolution) + " -q",
                              w + "/data_input.log"),
            0)
      << test::tool("data_input") << " failed, see " << w << "/data_input.log";
  ASSERT_EQ(test::run_command(test::tool("pre_process") + " " + w + "/geometry.json -o " + w + "/regions --system " + w +
                                  "/system.json -q",
                              w + "/pre_process.log"),
            0)
      << "pre_process failed, see " << w << "/pre_process.log";

  const GeometryFile g = read_geometry_file(w + "/geometry.json");
  const RegionIndex index = read_region_index_file(w + "/regions/index.json");
  std::vector<BoundaryFile> regions;
  for (const auto& e : index.regions) regions.push_back(read_boundary_file(w + "/regions/" + e.boundary));

  ReferenceDomain ref;
  build_reference(g, ref);
  EXPECT_EQ(static_cast<int>(regions.size()), ref.faces) << "one region per face of the domain";

  // 1. Loops and slits reproduce the segments, with identical nodes.
  std::map<std::pair<long, long>, int> loop_uses, slit_uses;
  for (const BoundaryFile& r : regions) {
    for (const BoundaryLoop& l : r.loops)
      for (std::size_t i = 0; i < l.point_ids.size(); ++i) {
        const long a = l.point_ids[i], b = l.point_ids[(i + 1) % l.point_ids.size()];
        ASSERT_EQ(l.points[i], g.points.at(a)) << "region " << r.region_id << " point id " << a;
        ++loop_uses[{std::min(a, b), std::max(a, b)}];
      }
    for (const BoundarySlit& s : r.slits)
      for (std::size_t i = 0; i + 1 < s.point_ids.size(); ++i)
        ++slit_uses[{std::min(s.point_ids[i], s.point_ids[i + 1]), std::max(s.point_ids[i], s.point_ids[i + 1])}];
  }
  std::size_t expected_loop_segments = 0, checked = 0;
  for (const GeometrySegment& s : g.segments) {
    Cdt::Face_handle f;
    int i = 0;
    ASSERT_TRUE(ref.cdt.is_edge(ref.vertex[s.a], ref.vertex[s.b], f, i))
        << "geometry segment " << s.a << "-" << s.b << " is split by a vertex on it";
    const int left = f->info(), right = f->neighbor(i)->info();
    const int sides = (left >= 1) + (right >= 1);
    const bool slit = sides == 2 && left == right;
    const std::pair<long, long> key{std::min(s.a, s.b), std::max(s.a, s.b)};
    const int loops = loop_uses.count(key) ? loop_uses[key] : 0;
    const int slits = slit_uses.count(key) ? slit_uses[key] : 0;
    EXPECT_EQ(loops, slit ? 0 : sides) << "segment " << g.points[s.a].x << "," << g.points[s.a].y << " - "
                                       << g.points[s.b].x << "," << g.points[s.b].y << " of " << g.entities.at(s.entity);
    EXPECT_EQ(slits, slit ? 1 : 0) << "segment " << s.a << "-" << s.b;
    expected_loop_segments += slit ? 0 : sides;
    ++checked;
  }
  std::size_t loop_segments = 0;
  for (const auto& [k, n] : loop_uses) loop_segments += n;
  EXPECT_EQ(loop_segments, expected_loop_segments) << "loops hold segments that are not in the geometry";

  // 2. Areas: the loops (outer clockwise minus counter-clockwise holes) add up to the domain.
  std::vector<double> region_areas;
  for (const BoundaryFile& r : regions) {
    pre_process::AreaSum sum;
    for (const BoundaryLoop& l : r.loops) sum.add_loop(l.points);
    EXPECT_LT(signed_area(r.loops.at(0).points), 0) << "outer loop of region " << r.region_id << " is not clockwise";
    for (std::size_t k = 1; k < r.loops.size(); ++k)
      EXPECT_GT(signed_area(r.loops[k].points), 0) << "hole " << k << " of region " << r.region_id << " is not counter-clockwise";
    region_areas.push_back(-sum.value());
    EXPECT_NEAR(-sum.value(), r.area, area_tolerance * std::fabs(r.area));
  }
  const double total = neumaier_sum(region_areas);
  const bool is_poly = fs::path(c.input).extension() == ".poly";
  const double domain = is_poly ? ref.area : contours_area(c.input);
  EXPECT_LE(std::fabs(total - domain), area_tolerance * domain) << "regions " << total << " vs domain " << domain;
  EXPECT_LE(std::fabs(index.domain_area - domain), area_tolerance * domain);
  if (!is_poly) {
    EXPECT_LE(std::fabs(ref.area - domain), 1e-11 * domain) << "CDT domain vs contours";
  }

  // 3. Gaps at least gap_spacings spacings wide, within each region.
  const BoundaryPaths paths(g);
  int at_floor = 0;
  double worst_gap = INFINITY;
  for (const BoundaryFile& r : regions) {
    const GapResult gap = narrowest_gap(r, g, paths);
    at_floor += gap.at_floor;
    EXPECT_GE(gap.worst_ratio, gap_fraction_required)
        << "region " << r.region_id << ": gap narrower than " << gap_spacings << " spacings: " << gap.where;
    worst_gap = std::min(worst_gap, gap.worst_ratio);
  }
  RecordProperty("narrowest_gap_in_spacings", std::to_string(gap_spacings * worst_gap));
  RecordProperty("gaps_at_spacing_floor", at_floor);
  RecordProperty("regions", static_cast<int>(regions.size()));
  RecordProperty("segments", static_cast<int>(checked));
}

INSTANTIATE_TEST_SUITE_P(AllCases, PreProcessSharedCases, testing::ValuesIn(all_cases()), case_name);

}  // namespace
}  // namespace offsetmesh
