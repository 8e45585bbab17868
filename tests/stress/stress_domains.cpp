#include "tests/stress/stress_domains.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "libcommon/json_file.hpp"

namespace offsetmesh::stress {

namespace {

constexpr double k_half_extent = 50;          // domains live in [0, 100]^2
constexpr double k_min_angle_deg = 20;        // no input angle sharper than this (degenerate tests do those)
constexpr double k_min_neck = 0.04;           // x half extent: vertex to non-adjacent edge, walk polygons
constexpr int k_placement_tries = 300;

// splitmix64: the same stream everywhere (std distributions are implementation-defined).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * (double(next() >> 11) * 0x1.0p-53); }
  int integer(int lo, int hi) { return lo + int(next() % std::uint64_t(hi - lo + 1)); }  // [lo, hi]

 private:
  std::uint64_t state_;
};

double angle_deg_at(Vec2 prev, Vec2 p, Vec2 next) {
  const Vec2 a = prev - p, b = next - p;
  return std::atan2(std::abs(cross(a, b)), dot(a, b)) * 180 / std::numbers::pi;
}

bool angles_ok(const std::vector<Vec2>& poly) {
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i)
    if (angle_deg_at(poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n]) < k_min_angle_deg) return false;
  return true;
}

// Star polygon around c: n vertices at sorted angles (gaps at least half the mean), radii in [rmin, rmax].
std::vector<Vec2> star_polygon(Rng& rng, Vec2 c, double rmin, double rmax, int n) {
  for (int attempt = 0;; ++attempt) {
    std::vector<double> angles(n);
    const double mean_gap = 2 * std::numbers::pi / n;
    const double start = rng.uniform(0, 2 * std::numbers::pi);
    double a = start;
    for (int i = 0; i < n; ++i) {
      angles[i] = a;
      a += mean_gap * rng.uniform(0.5, 1.5);
    }
    const double scale = 2 * std::numbers::pi / (a - start);  // wrap exactly once
    std::vector<Vec2> poly(n);
    for (int i = 0; i < n; ++i) {
      const double t = start + (angles[i] - start) * scale, r = rng.uniform(rmin, rmax);
      poly[i] = c + Vec2(std::cos(t), std::sin(t)) * r;
    }
    if (angles_ok(poly) || attempt > 200) return poly;
  }
}

bool segments_touch(Vec2 a, Vec2 b, Vec2 c, Vec2 d) { return segments_intersect(a, b, c, d); }

// Does moving vertex i keep the polygon simple, with angles >= the minimum and necks >= min_neck?
bool walk_move_ok(const std::vector<Vec2>& p, std::size_t i, double min_neck) {
  const std::size_t n = p.size();
  auto at = [&](std::size_t k) { return p[k % n]; };
  for (std::size_t k : {i + n - 1, i, i + 1})
    if (angle_deg_at(at(k + n - 1), at(k), at(k + 1)) < k_min_angle_deg) return false;
  const std::size_t ip = (i + n - 1) % n, in = (i + 1) % n;
  for (std::size_t e = 0; e < n; ++e) {
    const std::size_t f = (e + 1) % n;
    // edges (ip,i) and (i,in) against edge (e,f), when not adjacent
    if (e != ip && f != ip && e != i && f != i && segments_touch(at(ip), at(i), p[e], p[f])) return false;
    if (e != i && f != i && e != in && f != in && segments_touch(at(i), at(in), p[e], p[f])) return false;
    // necks: the moved vertex against non-adjacent edges, and the moved edges' other ends
    if (e != i && f != i && point_segment_distance(p[i], p[e], p[f]) < min_neck) return false;
    if (e != ip && f != ip && e != i && f != i && point_segment_distance(p[e], at(ip), at(i)) < min_neck) return false;
    if (e != i && f != i && e != in && f != in && point_segment_distance(p[e], at(i), at(in)) < min_neck) return false;
  }
  return true;
}

std::vector<Vec2> walk_polygon(Rng& rng, int n) {
  const Vec2 c(k_half_extent, k_half_extent);
  std::vector<Vec2> p(n);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    p[i] = c + Vec2(std::cos(t), std::sin(t)) * (0.6 * k_half_extent);
  }
  const double step = 0.12 * k_half_extent, min_neck = k_min_neck * k_half_extent;
  for (int move = 0; move < 40 * n; ++move) {
    const std::size_t i = std::size_t(rng.integer(0, n - 1));
    const Vec2 old = p[i];
    p[i] = old + Vec2(rng.uniform(-step, step), rng.uniform(-step, step));
    const bool inside_box = p[i].x >= 0 && p[i].y >= 0 && p[i].x <= 2 * k_half_extent && p[i].y <= 2 * k_half_extent;
    if (!inside_box || !walk_move_ok(p, i, min_neck)) p[i] = old;
  }
  return p;
}

double distance_to_polygon(Vec2 q, const std::vector<Vec2>& poly) {
  double d = INFINITY;
  for (std::size_t i = 0; i < poly.size(); ++i) d = std::min(d, point_segment_distance(q, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

void make_ccw(std::vector<Vec2>& poly) {
  if (signed_area(poly) < 0) std::reverse(poly.begin(), poly.end());
}

Json points_json(const std::vector<Vec2>& poly) {
  Json a = Json::array();
  for (const Vec2& p : poly) a.push_back({p.x, p.y});
  return a;
}

}  // namespace

double StressDomain::domain_area() const {
  double a = std::abs(signed_area(outer.points));
  for (const auto& h : holes) a -= std::abs(signed_area(h.points));
  for (const auto& h : inclusion_holes) a -= std::abs(signed_area(h.points));
  return a;
}

double StressDomain::matrix_area() const {
  double a = std::abs(signed_area(outer.points));
  for (const auto& h : holes) a -= std::abs(signed_area(h.points));
  for (const auto& r : inclusions) a -= std::abs(signed_area(r.points));
  return a;
}

double StressDomain::inclusion_area(std::size_t j) const {
  double a = std::abs(signed_area(inclusions[j].points));
  for (std::size_t k = 0; k < inclusion_holes.size(); ++k)
    if (inclusion_hole_owner[k] == int(j)) a -= std::abs(signed_area(inclusion_holes[k].points));
  return a;
}

std::size_t StressDomain::vertex_count() const {
  std::size_t n = outer.points.size();
  for (const auto* list : {&holes, &inclusions, &inclusion_holes})
    for (const auto& p : *list) n += p.points.size();
  return n;
}

std::string StressDomain::problem_json() const {
  Json entities = Json::array(), holes_json = Json::array(), regions = Json::array();
  entities.push_back({{"name", outer.name}, {"type", "polyline"}, {"closed", true}, {"group", "outer"}, {"points", points_json(outer.points)}});
  regions.push_back({{"name", "matrix"}, {"material", "a"}, {"loop", outer.name}});
  for (const auto& h : holes) {
    entities.push_back({{"name", h.name}, {"type", "polyline"}, {"closed", true}, {"group", "holes"}, {"points", points_json(h.points)}});
    holes_json.push_back(h.name);
  }
  for (const auto& r : inclusions) {
    entities.push_back({{"name", r.name}, {"type", "polyline"}, {"closed", true}, {"points", points_json(r.points)}});
    regions.push_back({{"name", r.name}, {"material", "b"}, {"loop", r.name}});
  }
  for (const auto& h : inclusion_holes) {
    entities.push_back({{"name", h.name}, {"type", "polyline"}, {"closed", true}, {"group", "holes"}, {"points", points_json(h.points)}});
    holes_json.push_back(h.name);
  }
  Json doc = {{"format", "offsetmesh-problem"},
              {"version", 1},
              {"title", "stress domain seed " + std::to_string(seed) + " (" + kind + ")"},
              {"boundary_resolution", boundary_resolution},
              {"entities", entities},
              {"regions", regions},
              {"holes", holes_json},
              {"materials", {{"a", {{"c", 1}, {"k", 1}, {"omega", 0}, {"Ta", 0}}}, {"b", {{"c", 2}, {"k", 3}, {"omega", 0}, {"Ta", 0}}}}}};
  return doc.dump(1) + "\n";
}

StressDomain make_domain(std::uint64_t seed) {
  Rng rng(seed);
  StressDomain d;
  d.seed = seed;
  d.kind = seed % 2 == 0 ? "star" : "walk";
  d.boundary_resolution = rng.integer(20, 80);
  const Vec2 c(k_half_extent, k_half_extent);
  d.outer.name = "outer";
  d.outer.points = d.kind == "star" ? star_polygon(rng, c, 0.55 * k_half_extent, k_half_extent, rng.integer(6, 40))
                                    : walk_polygon(rng, rng.integer(8, 30));
  make_ccw(d.outer.points);
  const BoundingBox box = bounding_box(d.outer.points);
  const double extent = std::max(box.max.x - box.min.x, box.max.y - box.min.y);
  const double h0 = extent / d.boundary_resolution;
  d.clearance = rng.uniform(1.0, 3.0) * h0;

  const int holes = rng.integer(0, 4), inclusions = rng.integer(0, 2);
  struct Disc { Vec2 c; double r; };
  std::vector<Disc> discs;
  for (int k = 0; k < holes + inclusions; ++k) {
    for (int attempt = 0; attempt < k_placement_tries; ++attempt) {
      const Vec2 q(rng.uniform(box.min.x, box.max.x), rng.uniform(box.min.y, box.max.y));
      if (!point_in_polygon(q, d.outer.points)) continue;
      double r = std::min(rng.uniform(0.06, 0.25) * k_half_extent, distance_to_polygon(q, d.outer.points) - d.clearance);
      for (const Disc& o : discs) r = std::min(r, distance(q, o.c) - o.r - d.clearance);
      if (r < std::max(0.04 * k_half_extent, h0)) continue;
      discs.push_back({q, r});
      StressPolygon poly;
      poly.points = star_polygon(rng, q, 0.6 * r, r, rng.integer(5, 20));
      make_ccw(poly.points);
      if (k < holes) {
        poly.name = "hole-" + std::to_string(d.holes.size() + 1);
        d.holes.push_back(std::move(poly));
      } else {
        poly.name = "inc-" + std::to_string(d.inclusions.size() + 1);
        d.inclusions.push_back(std::move(poly));
        const double rh = std::min(0.3 * r, distance_to_polygon(q, d.inclusions.back().points) - d.clearance);
        if (rng.uniform(0, 1) < 0.3 && rh > 0.1 * r) {  // the inclusion gets a hole of its own
          StressPolygon h;
          h.name = "inchole-" + std::to_string(d.inclusions.size());
          h.points = star_polygon(rng, q, 0.6 * rh, rh, rng.integer(5, 12));
          make_ccw(h.points);
          d.inclusion_holes.push_back(std::move(h));
          d.inclusion_hole_owner.push_back(int(d.inclusions.size()) - 1);
        }
      }
      break;
    }
  }
  return d;
}

}  // namespace offsetmesh::stress
