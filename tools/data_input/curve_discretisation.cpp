#include "tools/data_input/curve_discretisation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include <boost/function_output_iterator.hpp>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/data_input/region_seeds.hpp"

namespace offsetmesh::data_input {

namespace {

// A number for a message: integers in full, others to six significant digits.
std::string format_number(double v) {
  char text[64];
  if (v == std::round(v) && std::fabs(v) < 1e15) std::snprintf(text, sizeof text, "%.0f", v);
  else std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// Arc positions in [0, L] of the points of one piece (both ends included) for spacing h(p).
// Equidistributes the integral of 1/h along the piece, so the segments follow h and are exactly
// equal where h is constant.
// `probed` (if given) gets the box of the points where h was read and `probed_h` the largest value
// read: h elsewhere, or lowered nowhere below that, cannot change the positions.
std::vector<double> piece_positions(const Curve& curve, bool closed, const SizeFunction& h,
                                    const DiscretisationOptions& options, BoundingBox* probed = nullptr,
                                    double* probed_h = nullptr) {
  const double length = curve.length();
  // March along the piece accumulating I(s) = integral of ds / h.
  std::vector<double> s_table{0.0}, i_table{0.0};
  auto h_at = [&](double at) {
    const Vec2 p = curve.point_at(at);
    const double value = h(p);
    if (probed) probed->add(p);
    if (probed_h) *probed_h = std::max(*probed_h, value);
    return value;
  };
  double s = 0, h_prev = h_at(0);
  const double min_step = length * 1e-9;
  while (s < length) {
    const double step = std::max(min_step, options.march_fraction * h_prev);
    const double s_next = std::min(length, s + step);
    const double h_next = h_at(s_next);
    i_table.push_back(i_table.back() + (s_next - s) * 0.5 * (1.0 / h_prev + 1.0 / h_next));
    s_table.push_back(s_next);
    s = s_next;
    h_prev = h_next;
  }
  const double total = i_table.back();
  // ceil with a small allowance so that a length of exactly k spacings gives k segments.
  constexpr double count_allowance = 1e-6;
  int n = std::max(1, int(std::ceil(total - count_allowance)));
  if (closed) n = std::max(n, options.min_segments_closed);
  else if (!curve.is_straight()) n = std::max(n, options.min_segments_curve);
  std::vector<double> positions{0.0};
  std::size_t j = 0;
  for (int k = 1; k < n; ++k) {
    const double target = total * double(k) / n;
    while (j + 1 < i_table.size() && i_table[j + 1] < target) ++j;
    const double i0 = i_table[j], i1 = i_table[j + 1];
    const double t = i1 > i0 ? (target - i0) / (i1 - i0) : 0.0;
    positions.push_back(s_table[j] + t * (s_table[j + 1] - s_table[j]));
  }
  positions.push_back(length);
  return positions;
}

struct Discrete {
  GeometryFile geometry;
  std::vector<std::vector<int>> piece_points;     // ordered point indices along each piece
  std::vector<std::vector<double>> piece_positions;
  std::vector<bool> tip_segment;                  // per geometry segment: the one segment at a wedge tip
};

// Sharp wedge tips: a vertex where two straight pieces meet at an angle theta below
// wedge_tip_angle_deg. Across such a wedge, at distance s from the tip, the sides are s sin(theta)
// apart; closer to the tip than where that reaches gap_spacings segment lengths (at the wedge floor
// the spacing cannot follow the width), every segment would make a sliver between the two sides.
// Those points are dropped: one segment from the tip to the first point where the width is
// gap_spacings spacings, and the triangle on it sits in the input corner (excluded from quality).
struct WedgeTip {
  double sin_angle = 0;     // 0: not a tip
  double reach = 0;         // the shorter side: the width estimate holds only that far
  double cut = 0;           // > 0: a sector tip (sector_tips): the points nearer the tip than this go
  // A sector tip whose piece has a wide domain sector on its other side (sector_tips): +1 or -1, the
  // side (left / right of the piece's direction away from the tip) where the graded fan goes; 0 none.
  int fan_side = 0;
};

// Whether p lies inside the domain bounded by the segments (even-odd rule, a ray towards +x):
// segments are bucketed into horizontal rows of height `row`, so a query reads one row.
class EvenOddTest {
 public:
  EvenOddTest(const std::vector<Vec2>& points, const std::vector<GeometrySegment>& segments, BoundingBox box, double row)
      : points_(points), box_(box), row_(row > 0 ? row : 1) {
    rows_.resize(std::size_t(std::clamp(std::ceil(box.height() / row_) + 1, 1.0, 1e6)));
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const double y0 = std::min(points[segments[k].a].y, points[segments[k].b].y);
      const double y1 = std::max(points[segments[k].a].y, points[segments[k].b].y);
      for (std::size_t r = row_of(y0); r <= row_of(y1); ++r) rows_[r].push_back({segments[k].a, segments[k].b});
    }
  }
  bool inside(Vec2 p) const {
    bool in = false;
    for (const auto& [ia, ib] : rows_[row_of(p.y)]) {
      const Vec2 a = points_[ia], b = points_[ib];
      if ((a.y > p.y) == (b.y > p.y)) continue;
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (x > p.x) in = !in;
    }
    return in;
  }

 private:
  std::size_t row_of(double y) const {
    return std::size_t(std::clamp(std::floor((y - box_.min.y) / row_), 0.0, double(rows_.size() - 1)));
  }
  const std::vector<Vec2>& points_;
  BoundingBox box_;
  double row_;
  std::vector<std::vector<std::pair<int, int>>> rows_;
};

// Per model vertex: how many piece ends meet there (a closed piece counts twice), and the (piece,
// end) pairs of the open pieces that start (end 0) or finish (end 1) there.
struct VertexIncidence {
  std::vector<int> degree;
  std::vector<std::vector<std::pair<int, int>>> incident;
};
VertexIncidence vertex_incidence(const BoundaryModel& model) {
  VertexIncidence v{std::vector<int>(model.vertices.size(), 0),
                    std::vector<std::vector<std::pair<int, int>>>(model.vertices.size())};
  for (std::size_t i = 0; i < model.pieces.size(); ++i) {
    const Piece& piece = model.pieces[i];
    ++v.degree[piece.start];
    ++v.degree[piece.end];
    if (piece.start == piece.end) continue;
    v.incident[piece.start].push_back({int(i), 0});
    v.incident[piece.end].push_back({int(i), 1});
  }
  return v;
}

// The wedge tips of the model, per piece end (start, end). At a vertex of two pieces the narrow
// side must be inside the domain (even-odd rule over the discretised boundary `d`): at a notch the
// domain is on the reflex side, where long segments would only coarsen the mesh. Vertices of three
// or more pieces (lines crossing at a shallow angle, as in la.poly) are sector_tips' (a cut per
// piece end there left a short side uncut facing one long segment; docs/decisions.md#sector-tips).
using PieceTips = std::vector<std::array<WedgeTip, 2>>;
PieceTips wedge_tips(const BoundaryModel& model, const FeatureSizeOptions& fs, const Discrete& d, BoundingBox box,
                     double h0) {
  PieceTips tips(model.pieces.size());
  if (!(fs.wedge_tip_angle_deg > 0)) return tips;
  const auto [degree, incident] = vertex_incidence(model);
  const double max_angle = fs.wedge_tip_angle_deg * std::numbers::pi / 180.0;
  constexpr double probe_fraction = 1e-3;  // a probe on the bisector, this fraction of the shorter side out
  std::optional<EvenOddTest> domain;
  for (std::size_t v = 0; v < model.vertices.size(); ++v) {
    if (incident[v].size() != 2 || degree[v] != 2) continue;
    Vec2 unit[2];
    double length[2];
    bool straight = true;
    for (int j = 0; j < 2; ++j) {
      const auto [i, end] = incident[v][j];
      const Piece& piece = model.pieces[i];
      straight = straight && piece.curve->is_straight();
      const Vec2 u = model.vertices[end == 0 ? piece.end : piece.start] - model.vertices[v];
      length[j] = norm(u);
      if (!(length[j] > 0)) straight = false;
      else unit[j] = u * (1.0 / length[j]);
    }
    if (!straight) continue;
    const double angle = std::atan2(std::fabs(cross(unit[0], unit[1])), dot(unit[0], unit[1]));
    if (!(angle < max_angle)) continue;
    const double reach = std::min(length[0], length[1]);
    if (!domain) domain.emplace(d.geometry.points, d.geometry.segments, box, h0);
    const Vec2 probe = model.vertices[v] + (unit[0] + unit[1]) * (0.5 * probe_fraction * reach);
    if (!domain->inside(probe)) continue;
    for (const auto& [i, end] : incident[v]) tips[i][end] = {std::sin(angle), reach};
  }
  return tips;
}

// The faces of the discretised boundary: whether the face on the left of the directed segment from
// point `from` to point `to` is a bounded face of the domain (found by a walk that turns as far right
// as it can at every point; a positive area is a bounded face, a negative one the outer side of a
// connected boundary component) that holds no hole point. Every directed segment of a walk is
// remembered with the answer, so the walks together cost O(segments) whatever the number of queries.
class FaceWalk {
 public:
  FaceWalk(const GeometryFile& g, const std::vector<Vec2>& holes) : points_(g.points), holes_(holes), around_(g.points.size()) {
    for (const GeometrySegment& s : g.segments) {
      if (s.a == s.b) continue;
      around_[s.a].push_back(s.b);
      around_[s.b].push_back(s.a);
    }
    for (std::size_t i = 0; i < around_.size(); ++i) {
      auto& list = around_[i];
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
      std::sort(list.begin(), list.end(), [&](int x, int y) { return direction(int(i), x) < direction(int(i), y); });
    }
    steps_ = 2 * g.segments.size() + 2;
  }
  bool domain_face_left_of(int from, int to) {
    if (const auto known = answer_.find(key(from, to)); known != answer_.end()) return known->second;
    std::vector<long long> walked;
    loop_.clear();
    double twice_area = 0;
    bool closed = false;
    int u = from, w = to;
    for (std::size_t step = 0; step < steps_; ++step) {
      loop_.push_back(points_[u]);
      walked.push_back(key(u, w));
      twice_area += cross(points_[u], points_[w]);
      // At w, coming from u: the next neighbour clockwise from u keeps the face on the left.
      const auto& list = around_[w];
      const auto at = std::find(list.begin(), list.end(), u);
      if (at == list.end()) break;
      const int next = at == list.begin() ? list.back() : *(at - 1);
      u = w;
      w = next;
      if (u == from && w == to) { closed = true; break; }
    }
    // No closed walk cannot happen on a consistent boundary: treated as no domain face.
    const bool inside = closed && twice_area > 0 &&
                        std::none_of(holes_.begin(), holes_.end(), [&](Vec2 p) { return inside_loop(p); });
    for (const long long k : walked) answer_[k] = inside;
    return inside;
  }

 private:
  static long long key(int from, int to) { return (long long)from << 32 | (unsigned)to; }
  double direction(int i, int j) const { return std::atan2(points_[j].y - points_[i].y, points_[j].x - points_[i].x); }
  bool inside_loop(Vec2 p) const {
    bool in = false;
    for (std::size_t i = 0, j = loop_.size() - 1; i < loop_.size(); j = i++) {
      const Vec2 a = loop_[i], b = loop_[j];
      if ((a.y > p.y) == (b.y > p.y)) continue;
      if (a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) > p.x) in = !in;
    }
    return in;
  }
  const std::vector<Vec2>& points_;
  const std::vector<Vec2>& holes_;
  std::vector<std::vector<int>> around_;
  std::size_t steps_ = 0;
  std::vector<Vec2> loop_;
  std::unordered_map<long long, bool> answer_;
};

// Sharp sectors at vertices of three or more pieces (lines that cross or touch at a shallow
// angle: la.poly's lens-shaped layers, 4.1 and 5.6 degrees at a vertex of four pieces). Between two
// angularly neighbouring straight pieces that meet under wedge_tip_angle_deg, with a bounded face of
// the domain between them (a face walk of positive area holding no hole point), the wedge is s
// sin(theta) wide at distance s from the tip. Both sides are cut at one common distance, so that
// the tip triangle joins two points equally far out (a cut per side, as for two-piece tips, left a
// short side uncut facing one long segment: 0.5 degrees); inside the zone where the wedge floor is
// more than half the width, the spacing grades down towards the cut in proportion to the width
// (samples of h along both sides), so that every segment there faces a gap of gap_spacings
// segments. The cut lies at min(h0, half the shorter side, where the floor spacing fits).
// The sector on the other side of each cut piece gets a graded fan (tip_fans) when it is a domain face
// at least fan_min_sector_deg wide, so that the fan's last point stays well inside it.
constexpr double fan_min_sector_deg = 90.0;

void sector_tips(const BoundaryModel& model, const FeatureSizeOptions& fs, const Discrete& d, double h0,
                 double h_floor, double h_floor_wedge, PieceTips& tips, SizeFunction& h) {
  if (!(fs.wedge_tip_angle_deg > 0)) return;
  const auto [degree, incident] = vertex_incidence(model);
  const double max_angle = fs.wedge_tip_angle_deg * std::numbers::pi / 180.0;
  std::optional<FaceWalk> walk;
  struct End { int piece, end, first_point; double direction; };
  for (std::size_t v = 0; v < model.vertices.size(); ++v) {
    if (incident[v].size() < 3 || degree[v] != int(incident[v].size())) continue;
    std::vector<End> ends;
    for (const auto& [i, end] : incident[v]) {
      const auto& ids = d.piece_points[i];
      const int first = end == 0 ? ids[1] : ids[ids.size() - 2];
      const Vec2 u = d.geometry.points[first] - model.vertices[v];
      ends.push_back({i, end, first, std::atan2(u.y, u.x)});
    }
    std::sort(ends.begin(), ends.end(), [](const End& a, const End& b) { return a.direction < b.direction; });
    const std::size_t n_ends = ends.size();
    // The sector counterclockwise from ends[j] to ends[j + 1].
    auto sector_angle = [&](std::size_t j) {
      double angle = ends[(j + 1) % n_ends].direction - ends[j].direction;
      if (j + 1 == n_ends) angle += 2 * std::numbers::pi;
      return angle;
    };
    const double fan_min_angle = fan_min_sector_deg * std::numbers::pi / 180.0;
    // Whether the sector counterclockwise from ends[j] is wide enough for a fan and a domain face.
    auto fan_sector = [&](std::size_t j) {
      if (!(sector_angle(j) >= fan_min_angle)) return false;
      if (!walk) walk.emplace(d.geometry, model.holes);
      return walk->domain_face_left_of(int(v), ends[j].first_point);
    };
    for (std::size_t j = 0; j < n_ends; ++j) {
      const End& a = ends[j];  // the sector runs counterclockwise from a to b
      const End& b = ends[(j + 1) % n_ends];
      const double angle = sector_angle(j);
      if (!(angle > 0 && angle < max_angle)) continue;
      const Piece& pa = model.pieces[a.piece];
      const Piece& pb = model.pieces[b.piece];
      if (!pa.curve->is_straight() || !pb.curve->is_straight()) continue;
      if (!walk) walk.emplace(d.geometry, model.holes);
      if (!walk->domain_face_left_of(int(v), a.first_point)) continue;
      const double sin_angle = std::sin(angle);
      const double reach = std::min(pa.curve->length(), pb.curve->length());
      const double zone = fs.gap_spacings * h_floor_wedge / sin_angle;  // the floor spacing fits from here
      constexpr double short_side_fraction = 0.5;  // the shorter side keeps points beyond the cut
      // The cut where the wedge is this many floor spacings wide: the first strip beyond it (points
      // aligned on both sides, at the floor spacing) has triangles of atan(0.5) = 26.6 degrees, above
      // the 25 target, and the tip segment is 0.5 / sin(theta) times its neighbour: the jump the
      // regions on the far sides of the two pieces see, which the graded fans (tip_fans) carry. (0.47,
      // atan 25.2 degrees, left strip triangles of 24.5 on la r85 where the points of the two sides
      // are not aligned; 0.55 and 0.6 gave la r50 21.0 / 19.6 with no fan, 16.9 with it. Before the
      // fans, at --gap-spacings 2: 0.47 gave 22.9 / 24.2 / 25.0 degrees on la r50 / r85 / the 4-piece
      // test, and with the sector samples still added after the rounds 0.7 19.4 / 27.0 / 14.0, 1.0
      // 18.6 / 16.1 / 10.4.)
      constexpr double tip_width_spacings = 0.5;
      const double cut = std::min({h0, short_side_fraction * reach, zone, tip_width_spacings * h_floor / sin_angle});
      // Side of the fan, relative to the piece's direction away from v: a's other sector lies clockwise
      // from a (its right), b's counterclockwise from b (its left).
      const int fan_a = fan_sector((j + n_ends - 1) % n_ends) ? -1 : 0;
      const int fan_b = fan_sector((j + 1) % n_ends) ? +1 : 0;
      for (const auto& [e, fan] : {std::pair{&a, fan_a}, std::pair{&b, fan_b}}) {
        WedgeTip& tip = tips[e->piece][e->end];
        if (tip.sin_angle > 0 && tip.sin_angle <= sin_angle) continue;
        tip = {sin_angle, reach, cut, fan};
      }
      // Spacing equal to the width (a strip of nearly square quads, two good triangles each)
      // between the cut and where the width reaches the wedge floor (beyond, the feature-size rounds
      // already hold the spacing at the floor or half the width), or the end of the shorter side.
      const double ratio = sin_angle;
      constexpr double sample_step = 0.5;  // samples every half of the local spacing
      const double zone_end = std::min(h_floor_wedge / sin_angle, reach);
      for (const End* e : {&a, &b}) {
        const Piece& piece = model.pieces[e->piece];
        const double length = piece.curve->length();
        for (double at = cut; at < zone_end; at += sample_step * std::max(h_floor, at * ratio))
          h.add_sample(piece.curve->point_at(e->end == 0 ? at : length - at), std::max(h_floor, at * ratio));
      }
    }
  }
}

// Drops the points of one piece that lie inside a wedge tip zone (see WedgeTip) at either end;
// returns whether it cut at the start and at the end.
std::array<bool, 2> cut_wedge_tips(std::vector<double>& positions, const WedgeTip& at_start, const WedgeTip& at_end,
                                   double gap_spacings, double max_segment) {
  const std::size_t n = positions.size() - 1;  // segments
  if (n < 2) return {false, false};
  const double length = positions[n];
  std::size_t first = 1, last = n - 1;         // the first and last interior point kept
  if (at_start.cut > 0) {
    std::size_t k = 1;
    while (k + 1 <= n && positions[k] < at_start.cut) ++k;
    if (k < n) first = k;
  } else if (at_start.sin_angle > 0) {
    std::size_t k = 1;
    while (k + 1 <= n && positions[k] * at_start.sin_angle < gap_spacings * (positions[k + 1] - positions[k])) ++k;
    // No segment longer than h0 (geometry.md): a wide zone keeps its outer points.
    while (k > 1 && positions[k] > max_segment) --k;
    if (k < n && positions[k] <= at_start.reach) first = k;
  }
  if (at_end.cut > 0) {
    std::size_t k = n - 1;
    while (k >= 1 && length - positions[k] < at_end.cut) --k;
    if (k >= 1) last = k;
  } else if (at_end.sin_angle > 0) {
    std::size_t k = n - 1;
    while (k >= 1 && (length - positions[k]) * at_end.sin_angle < gap_spacings * (positions[k] - positions[k - 1])) --k;
    while (k + 1 < n && k >= 1 && length - positions[k] > max_segment) ++k;
    if (k >= 1 && length - positions[k] <= at_end.reach) last = k;
  }
  if (first > last) return {false, false};  // the two zones meet: leave the piece as it is
  if (first == 1 && last == n - 1) return {false, false};
  std::vector<double> kept{0.0};
  for (std::size_t k = first; k <= last; ++k) kept.push_back(positions[k]);
  kept.push_back(length);
  positions = std::move(kept);
  return {first > 1, last < n - 1};
}

// Graded fans beside cut sector tips. A piece cut at a sharp sector (sector_tips) has its tip segment
// T (length L, from the vertex v to the first kept point C) followed by segments of s, L / s = 5 to 7
// on la.poly: the sector on the piece's other side sees that jump at C, where the boundary runs
// straight on (180 degrees), and mesh2d, which may not split T, made flat triangles there (18.9
// degrees on la r85 at --gap-spacings 2, 23.7 on la r50 at 2.5 with the cut at 0.5 floor spacings). A fan of fan_triangles
// triangles at C spans those 180 degrees: fixed points A_j = C + s r^j (cos(j pi / k) u + sin(j pi /
// k) n), j = 1 .. k - 1, with r = (L / s)^(1 / k), u along the piece away from v and n towards the
// other sector; the last fan triangle is C, A_(k-1), v. Its triangles have an apex of 180 / k degrees
// and sides in the ratio r (k = 5, r about 1.4 on la: 36 degrees at worst). A fan is left out where L is under
// fan_min_ratio segments s (no jump), or where a point lies nearer than fan_clearance s r^j to a
// boundary segment (the sector is too small for it) or to a point of another fan.
// Five fan triangles: the fewest that keep la.poly above 26.5 degrees at every --gap-spacings
// (docs/decisions.md#wedge-fans).
constexpr int fan_triangles = 5;
constexpr double fan_min_ratio = 2.0;
constexpr double fan_clearance = 0.5;

std::vector<Vec2> tip_fans(const BoundaryModel& model, const PieceTips& tips, const Discrete& d) {
  std::vector<Vec2> fans;
  namespace bg = boost::geometry;
  namespace bgi = boost::geometry::index;
  using RPoint = bg::model::point<double, 2, bg::cs::cartesian>;
  using RBox = bg::model::box<RPoint>;
  std::optional<SegmentBoxes> segments;     // built at the first fan
  bgi::rtree<RPoint, bgi::rstar<16>> placed;  // the fans kept so far
  std::vector<int> near;
  const GeometryFile& g = d.geometry;
  for (std::size_t i = 0; i < model.pieces.size(); ++i) {
    const auto& pos = d.piece_positions[i];
    const std::size_t n = pos.size() - 1;  // segments
    for (int end = 0; end < 2; ++end) {
      const WedgeTip& tip = tips[i][end];
      if (tip.fan_side == 0 || !(tip.cut > 0) || n < 2) continue;
      const double length = pos[n];
      const double tip_length = end == 0 ? pos[1] : length - pos[n - 1];
      const double next = end == 0 ? pos[2] - pos[1] : pos[n - 1] - pos[n - 2];
      if (!(tip_length > fan_min_ratio * next)) continue;
      const Piece& piece = model.pieces[i];
      const Vec2 v = model.vertices[end == 0 ? piece.start : piece.end];
      const Vec2 c = g.points[d.piece_points[i][end == 0 ? 1 : n - 1]];
      const Vec2 u = (c - v) * (1.0 / distance(c, v));
      const Vec2 normal = Vec2(-u.y, u.x) * double(tip.fan_side);
      const double r = std::pow(tip_length / next, 1.0 / fan_triangles);
      std::vector<Vec2> fan;
      bool clear = true;
      for (int j = 1; j < fan_triangles && clear; ++j) {
        const double phi = j * std::numbers::pi / fan_triangles, a = next * std::pow(r, j);
        const Vec2 p = c + (u * std::cos(phi) + normal * std::sin(phi)) * a;
        if (!segments) {
          std::vector<std::array<int, 2>> ends;
          ends.reserve(g.segments.size());
          for (const GeometrySegment& sg : g.segments) ends.push_back({sg.a, sg.b});
          segments.emplace(g.points, ends);
        }
        const double reach = fan_clearance * a;
        near.clear();
        segments->boxes_near(p, reach, near);
        for (const int k : near)
          if (point_segment_distance(p, g.points[g.segments[k].a], g.points[g.segments[k].b]) < reach) clear = false;
        const RBox query(RPoint(p.x - reach, p.y - reach), RPoint(p.x + reach, p.y + reach));
        placed.query(bgi::intersects(query), boost::make_function_output_iterator([&](const RPoint& q) {
          if (distance(p, Vec2(bg::get<0>(q), bg::get<1>(q))) < reach) clear = false;
        }));
        fan.push_back(p);
      }
      if (!clear) continue;
      for (const Vec2& p : fan) placed.insert(RPoint(p.x, p.y));
      fans.insert(fans.end(), fan.begin(), fan.end());
    }
  }
  return fans;
}

// A piece's positions from an earlier build, valid while no sample added since reaches the points
// where its march read h (box `probed`, largest value read `probed_h`): the feature-size rounds
// then redo only the pieces near their new samples, so a round costs what it changes, not the
// whole boundary.
struct PieceCache {
  std::vector<double> positions;
  BoundingBox probed;
  double probed_h = 0;
  bool valid = false;
};
using PositionsCache = std::vector<PieceCache>;

// Drops the cached pieces that a sample of `additions` (point, value) changes: h(q) <= probed_h
// on the piece's probed points, and a new sample lowers it only where value + grading |q - p| is
// below that, so only within (probed_h - value) / grading of the sample.
void invalidate_near(PositionsCache& cache, const std::vector<std::pair<Vec2, double>>& additions, double h0, double grading) {
  if (additions.empty()) return;
  double reach = 0;  // the farthest any addition reaches (h <= h0 everywhere)
  for (const auto& [p, value] : additions) reach = std::max(reach, (h0 - value) / grading);
  if (!(reach > 0)) return;
  // Additions in cells of size `reach`: a piece's box meets the reach of those in its cells and
  // their 8 neighbours only.
  std::unordered_map<long long, std::vector<int>> cells;
  auto key = [](long long x, long long y) { return x * 2654435761LL + y; };
  auto cell = [&](double v) { return (long long)std::floor(v / reach); };
  for (std::size_t k = 0; k < additions.size(); ++k) cells[key(cell(additions[k].first.x), cell(additions[k].first.y))].push_back(int(k));
  auto reached = [&](const PieceCache& c, int k) {
    const auto& [p, value] = additions[k];
    const double r = (c.probed_h - value) / grading;
    if (!(r > 0)) return false;
    const double dx = std::max({0.0, c.probed.min.x - p.x, p.x - c.probed.max.x});
    const double dy = std::max({0.0, c.probed.min.y - p.y, p.y - c.probed.max.y});
    return dx * dx + dy * dy < r * r;
  };
  for (PieceCache& c : cache) {
    if (!c.valid) continue;
    const long long x0 = cell(c.probed.min.x) - 1, x1 = cell(c.probed.max.x) + 1;
    const long long y0 = cell(c.probed.min.y) - 1, y1 = cell(c.probed.max.y) + 1;
    if ((x1 - x0 + 1) * (y1 - y0 + 1) > std::max<long long>(64, (long long)additions.size())) {
      // A piece longer than many cells: test every addition.
      for (std::size_t k = 0; k < additions.size() && c.valid; ++k)
        if (reached(c, int(k))) c.valid = false;
      continue;
    }
    for (long long y = y0; y <= y1 && c.valid; ++y)
      for (long long x = x0; x <= x1 && c.valid; ++x) {
        const auto found = cells.find(key(x, y));
        if (found == cells.end()) continue;
        for (const int k : found->second)
          if (reached(c, k)) {
            c.valid = false;
            break;
          }
      }
  }
}

Discrete build(const BoundaryModel& model, const SizeFunction& h, const DiscretisationOptions& options,
               const PieceTips* tips = nullptr, PositionsCache* cache = nullptr) {
  Discrete d;
  GeometryFile& g = d.geometry;
  g.points = model.vertices;
  d.piece_points.resize(model.pieces.size());
  d.piece_positions.resize(model.pieces.size());
  for (std::size_t i = 0; i < model.pieces.size(); ++i) {
    const Piece& piece = model.pieces[i];
    const bool closed = piece.start == piece.end;
    std::vector<double> positions;
    if (cache && (*cache)[i].valid) {
      positions = (*cache)[i].positions;
    } else {
      BoundingBox probed;
      double probed_h = 0;
      positions = piece_positions(*piece.curve, closed, h, options, &probed, &probed_h);
      if (cache) (*cache)[i] = {positions, probed, probed_h, true};
    }
    std::array<bool, 2> cut{false, false};
    if (tips && !closed && piece.curve->is_straight())
      cut = cut_wedge_tips(positions, (*tips)[i][0], (*tips)[i][1], options.feature.gap_spacings, h.h0());
    std::vector<int>& ids = d.piece_points[i];
    ids.push_back(piece.start);
    for (std::size_t k = 1; k + 1 < positions.size(); ++k) {
      ids.push_back(int(g.points.size()));
      g.points.push_back(piece.curve->point_at(positions[k]));
    }
    ids.push_back(piece.end);
    for (std::size_t k = 0; k + 1 < ids.size(); ++k) {
      g.segments.push_back({ids[k], ids[k + 1], piece.group, piece.entity});
      // A segment at a tip whose zone was cut: much longer than its neighbour.
      d.tip_segment.push_back((k == 0 && cut[0]) || (k + 2 == ids.size() && cut[1]));
    }
    d.piece_positions[i] = std::move(positions);
  }
  return d;
}

GapQueryInput gap_input(const BoundaryModel& model, const Discrete& d) {
  GapQueryInput in;
  in.points = d.geometry.points;
  in.vertex_count = int(model.vertices.size());
  for (std::size_t i = 0; i < model.pieces.size(); ++i) {
    const Piece& piece = model.pieces[i];
    in.piece_vertices.push_back({piece.start, piece.end});
    in.piece_length.push_back(piece.curve->length());
    in.piece_closed.push_back(piece.start == piece.end);
    const auto& ids = d.piece_points[i];
    const auto& pos = d.piece_positions[i];
    for (std::size_t k = 0; k + 1 < ids.size(); ++k) {
      in.segments.push_back({ids[k], ids[k + 1]});
      in.segment_start.push_back({int(i), pos[k]});
      in.segment_end.push_back({int(i), pos[k + 1]});
    }
  }
  return in;
}

// Gap samples: every point and points inside every segment, located on their piece, with the
// length of the segments there (the longer of a point's two; 0 for a free vertex). Three samples per
// segment, the middle one included, find a gap that narrows along the segment (a wedge) sooner.
constexpr int samples_per_segment = 3;

std::vector<GapSample> gap_samples(const BoundaryModel& model, const Discrete& d, const std::vector<bool>& changed,
                                   std::vector<double>& local_length) {
  std::vector<GapSample> samples;
  local_length.clear();
  std::vector<BoundaryLocation> vertex_where(model.vertices.size());
  std::vector<double> vertex_length(model.vertices.size(), 0.0);
  for (std::size_t i = 0; i < model.pieces.size(); ++i) {
    const Piece& piece = model.pieces[i];
    vertex_where[piece.start] = {int(i), 0.0};
    vertex_where[piece.end] = {int(i), piece.curve->length()};
    const auto& pos = d.piece_positions[i];
    vertex_length[piece.start] = std::max(vertex_length[piece.start], pos[1] - pos[0]);
    vertex_length[piece.end] = std::max(vertex_length[piece.end], pos[pos.size() - 1] - pos[pos.size() - 2]);
  }
  for (std::size_t v = 0; v < model.vertices.size(); ++v) {
    samples.push_back({model.vertices[v], vertex_where[v]});
    local_length.push_back(vertex_length[v]);
  }
  for (std::size_t i = 0; i < model.pieces.size(); ++i) {
    if (!changed[i]) continue;
    const auto& ids = d.piece_points[i];
    const auto& pos = d.piece_positions[i];
    for (std::size_t k = 0; k + 1 < ids.size(); ++k) {
      if (k > 0) {
        samples.push_back({d.geometry.points[ids[k]], {int(i), pos[k]}});
        local_length.push_back(std::max(pos[k] - pos[k - 1], pos[k + 1] - pos[k]));
      }
      for (int j = 0; j < samples_per_segment; ++j) {
        const double at = pos[k] + (pos[k + 1] - pos[k]) * (j + 0.5) / samples_per_segment;
        samples.push_back({model.pieces[i].curve->point_at(at), {int(i), at}});
        local_length.push_back(pos[k + 1] - pos[k]);
      }
    }
  }
  return samples;
}

// Spacing continuity at short pieces: a piece shorter than the spacing around it is one segment
// (a curve two, min_segments_curve), much shorter than the segments of the long pieces beside it,
// and the triangle on it then reaches far into the domain for its apex (mapbox-dude: a step 1 long
// between segments of 7, 17 degrees). Where the end segments of the pieces at a vertex (each at most
// h0) differ by more than continuity_ratio, a sample of the shortest at the vertex makes the
// neighbouring pieces grade down to it (by the grading of h, a ratio of about 1 + grading per
// segment). A vertex whose pieces are all alike gets none: a loop of 10^6 short polyline pieces adds
// no sample (a sample per vertex made its data_input 9x slower). Closed pieces have no neighbours.
void add_short_piece_samples(const BoundaryModel& model, const DiscretisationOptions& options, SizeFunction& h,
                             double h_floor) {
  constexpr double continuity_ratio = 1.5;
  const double h0 = h.h0();
  std::vector<double> shortest(model.vertices.size(), INFINITY), longest(model.vertices.size(), 0.0);
  for (const Piece& piece : model.pieces) {
    if (piece.start == piece.end) continue;
    const int segments = piece.curve->is_straight() ? 1 : std::max(1, options.min_segments_curve);
    const double end_segment = std::min(h0, std::max(h_floor, piece.curve->length() / segments));
    for (const int v : {piece.start, piece.end}) {
      shortest[v] = std::min(shortest[v], end_segment);
      longest[v] = std::max(longest[v], end_segment);
    }
  }
  for (std::size_t v = 0; v < model.vertices.size(); ++v)
    if (longest[v] > continuity_ratio * shortest[v] && shortest[v] < h(model.vertices[v]))
      h.add_sample(model.vertices[v], shortest[v]);
}

// The spacings the feature-size rounds work between.
struct SpacingBounds {
  double h0;             // the boundary resolution's spacing, the largest there is
  double floor;          // the smallest spacing a gap asks for
  double floor_wedge;    // the smallest at a gap between connected pieces (a wedge)
};

// Resource guard, before any point is made: at spacing h0 (the largest there is) the boundary
// gets about sum(length / h0) points; feature-size rounds only add to that, and are checked
// after each round.
void check_boundary_size(const BoundaryModel& model, const DiscretisationOptions& options, double h0) {
  double total_length = 0, estimate = double(model.vertices.size());
  for (const Piece& piece : model.pieces) {
    const double length = piece.curve->length();
    total_length += length;
    estimate += std::max(double(options.min_segments_curve), length / h0);
  }
  if (estimate > options.max_boundary_nodes)
    throw InputError(model.source + ": boundary resolution " + std::to_string(model.boundary_resolution) + " gives h0 = " +
                     format_number(h0) + " on " + format_number(total_length) + " of boundary: about " +
                     format_number(std::round(estimate)) + " boundary points, more than the limit of " +
                     format_number(options.max_boundary_nodes) +
                     "; lower the boundary resolution, or raise the limit with --max-boundary-nodes N");
}

void check_point_count(const BoundaryModel& model, const DiscretisationOptions& options, std::size_t points, int round) {
  if (double(points) > options.max_boundary_nodes)
    throw InputError(model.source + ": the feature-size refinement (round " + std::to_string(round) + ") gives " +
                     std::to_string(points) + " boundary points, more than the limit of " +
                     format_number(options.max_boundary_nodes) +
                     "; lower the boundary resolution, or raise the limit with --max-boundary-nodes N");
}

// Sharp sectors at vertices of 3+ pieces depend only on the boundary's shape: their spacing
// samples go in before the feature-size rounds, which then measure the gaps on that spacing.
// Rebuilds `d` when they add samples; returns the sector tips.
PieceTips add_sector_samples(const BoundaryModel& model, const DiscretisationOptions& options, const SpacingBounds& b,
                             SizeFunction& h, Discrete& d) {
  PieceTips sectors(model.pieces.size());
  const std::size_t samples_before_sectors = h.sample_count();
  sector_tips(model, options.feature, d, b.h0, b.floor, b.floor_wedge, sectors, h);
  if (h.sample_count() != samples_before_sectors) {
    d = build(model, h, options);
    check_point_count(model, options, d.geometry.points.size(), 1);
  }
  return sectors;
}

// One feature-size round's decisions: the spacing samples that bring each too-long segment at a
// narrow gap down to its target, every sample decided against this round's h.
std::vector<std::pair<Vec2, double>> gap_additions(const BoundaryModel& model, const DiscretisationOptions& options,
                                                   const SpacingBounds& b, const SizeFunction& h, const Discrete& d,
                                                   const std::vector<bool>& changed_pieces) {
  const FeatureSizeOptions& fs = options.feature;
  // A segment longer than its gap target is shrunk by the ratio, with this margin, next round.
  constexpr double shrink_margin = 0.98;
  constexpr double length_tolerance_rel = 1e-9;
  // Gaps up to gap_spacings * h0 wide need a spacing below h0.
  const double search_radius = fs.gap_spacings * b.h0;
  std::vector<double> local_length;
  std::vector<GapSample> samples = gap_samples(model, d, changed_pieces, local_length);
  // Only a gap narrower than gap_spacings times the local segment length asks for a change.
  constexpr double radius_margin = 1.01;
  for (std::size_t k = 0; k < samples.size(); ++k)
    samples[k].radius = fs.gap_spacings * radius_margin * (local_length[k] > 0 ? local_length[k] : h(samples[k].p));
  const std::vector<GapWidth> widths = gap_widths(gap_input(model, d), samples, search_radius, fs);
  std::vector<std::pair<Vec2, double>> additions;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (!std::isfinite(widths[k].width)) continue;
    const double floor = widths[k].connected ? b.floor_wedge : b.floor;
    const double target = std::max(floor, widths[k].width / fs.gap_spacings);
    // A free vertex has no segment: its neighbourhood follows h, so h itself must reach the target.
    const double actual = local_length[k] > 0 ? local_length[k] : h(samples[k].p);
    if (actual <= target * (1 + length_tolerance_rel)) continue;
    // At the floor h cannot go lower: the segment there is as short as allowed.
    if (h(samples[k].p) <= shrink_margin * floor * (1 + length_tolerance_rel)) continue;
    // Scale h here by the ratio the segment is too long (segments follow h only on average).
    const double value = shrink_margin * std::max(floor, std::min(target, h(samples[k].p) * target / actual));
    additions.push_back({samples[k].p, value});
  }
  return additions;
}

// The feature-size rounds: measure the gaps, shrink h where a segment is too long for its gap,
// rebuild, until nothing changes or fs.max_iterations; returns the rounds done.
int refine_at_gaps(const BoundaryModel& model, const DiscretisationOptions& options, const SpacingBounds& b,
                   SizeFunction& h, Discrete& d, PositionsCache& cache) {
  int iterations = 1;
  // Pieces whose points moved in the last round; the others' samples were satisfied and their
  // gaps (between the same exact curves) are unchanged, so they are not measured again.
  std::vector<bool> changed_pieces(model.pieces.size(), true);
  for (; iterations < options.feature.max_iterations; ++iterations) {
    const std::vector<std::pair<Vec2, double>> additions = gap_additions(model, options, b, h, d, changed_pieces);
    for (const auto& [p, value] : additions) h.add_sample(p, value);
    const std::size_t changes = additions.size();
    const bool changed = changes > 0;
    if (!changed) break;
    invalidate_near(cache, additions, b.h0, options.feature.grading);  // empty before the rounds' first build
    const auto redone = std::count_if(cache.begin(), cache.end(), [](const PieceCache& c) { return !c.valid; });
    Discrete next = build(model, h, options, nullptr, &cache);
    check_point_count(model, options, next.geometry.points.size(), iterations + 1);
    for (std::size_t i = 0; i < model.pieces.size(); ++i) changed_pieces[i] = next.piece_positions[i] != d.piece_positions[i];
    d = std::move(next);
    log_verbose("feature size round " + std::to_string(iterations) + ": " + std::to_string(changes) + " changes, " + std::to_string(h.sample_count()) +
                " reduced samples, smallest spacing " + std::to_string(h.min_value()) + ", " + std::to_string(redone) + " of " +
                std::to_string(model.pieces.size()) + " pieces redone");
  }
  return iterations;
}

// The rounds measured gaps on the full discretisation; the tip zones are cut from the final one
// (rebuilding `d`). Returns the fan points of the cut tips.
std::vector<Vec2> cut_tips(const BoundaryModel& model, const DiscretisationOptions& options, const BoundingBox& box,
                           double h0, const PieceTips& sectors, const SizeFunction& h, PositionsCache& cache,
                           Discrete& d) {
  PieceTips tips = wedge_tips(model, options.feature, d, box, h0);  // two-piece vertices only: no end is in both
  for (std::size_t i = 0; i < tips.size(); ++i)
    for (int end = 0; end < 2; ++end)
      if (sectors[i][end].sin_angle > 0 && !(tips[i][end].sin_angle > 0)) tips[i][end] = sectors[i][end];
  if (std::any_of(tips.begin(), tips.end(), [](const auto& t) { return t[0].sin_angle > 0 || t[1].sin_angle > 0; }))
    d = build(model, h, options, &tips, &cache);
  return tip_fans(model, tips, d);
}

// The geometry file's copy of the model's settings and names; fan points are free points after
// the boundary's: fixed mesh nodes (spacing h(p) below).
void copy_model(const BoundaryModel& model, double h0, const std::vector<Vec2>& fan_points, GeometryFile& g) {
  g.source = model.source;
  g.units = model.units;
  g.boundary_resolution = model.boundary_resolution;
  g.physics_resolution = model.physics_resolution;
  g.h0 = h0;
  g.entities = model.entities;
  g.groups = model.groups;
  g.regions = model.regions;
  g.default_material = model.default_material;
  g.holes = model.holes;
  g.fixed_points = model.fixed_vertices;
  for (const Vec2& p : fan_points) {
    g.fixed_points.push_back(int(g.points.size()));
    g.points.push_back(p);
  }
  g.convex_hull = model.convex_hull;
}

// Per-point spacing: the mean length of the point's segments, or h(p) for a free point; a point
// beside a cut wedge tip leaves that tip segment out (its spacing is the one along the wedge).
void set_point_spacing(const std::vector<bool>& tip_segment, const SizeFunction& h, GeometryFile& g) {
  std::vector<double> sum(g.points.size(), 0.0), tip_sum(g.points.size(), 0.0);
  std::vector<int> count(g.points.size(), 0), tip_count(g.points.size(), 0);
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    const GeometrySegment& s = g.segments[k];
    const double len = distance(g.points[s.a], g.points[s.b]);
    const bool tip = k < tip_segment.size() && tip_segment[k];
    auto& sums = tip ? tip_sum : sum;
    auto& counts = tip ? tip_count : count;
    sums[s.a] += len; sums[s.b] += len;
    ++counts[s.a]; ++counts[s.b];
  }
  for (std::size_t i = 0; i < g.points.size(); ++i)
    if (count[i] == 0) {
      sum[i] = tip_sum[i];
      count[i] = tip_count[i];
    }
  g.spacing.resize(g.points.size());
  for (std::size_t i = 0; i < g.points.size(); ++i)
    g.spacing[i] = count[i] > 0 ? sum[i] / count[i] : h(g.points[i]);
}

}  // namespace

BoundingBox model_bounding_box(const BoundaryModel& model) {
  BoundingBox box = bounding_box(model.vertices);
  for (const Piece& piece : model.pieces)
    for (const Vec2& p : piece.curve->extent_points()) box.add(p);
  return box;
}

GeometryFile discretise(const BoundaryModel& model, const DiscretisationOptions& options,
                        DiscretisationReport* report) {
  require(model.boundary_resolution > 0, model.source + ": boundary_resolution must be a positive integer, not " +
                                             std::to_string(model.boundary_resolution));
  const BoundingBox box = model_bounding_box(model);
  require(!box.empty() && box.largest_extent() > 0,
          model.source + ": the boundary has no extent (no entities, or all points coincide)");
  const double h0 = box.largest_extent() / model.boundary_resolution;
  const FeatureSizeOptions& fs = options.feature;
  const double h_floor = fs.min_spacing_ratio * h0;
  const SpacingBounds bounds{h0, h_floor, std::max(h_floor, fs.wedge_min_spacing_ratio * h0)};
  check_boundary_size(model, options, h0);

  SizeFunction h(box, h0, fs.grading);
  for (const auto& [p, value] : options.spacing_samples)
    if (value < h0) h.add_sample(p, std::max(h_floor, value));
  add_short_piece_samples(model, options, h, h_floor);
  Discrete d = build(model, h, options);
  check_point_count(model, options, d.geometry.points.size(), 1);
  const PieceTips sectors = add_sector_samples(model, options, bounds, h, d);
  PositionsCache cache(model.pieces.size());
  const int iterations = refine_at_gaps(model, options, bounds, h, d, cache);
  const std::vector<Vec2> fan_points = cut_tips(model, options, box, h0, sectors, h, cache, d);

  GeometryFile& g = d.geometry;
  copy_model(model, h0, fan_points, g);
  set_point_spacing(d.tip_segment, h, g);
  resolve_loop_seeds(model, d.piece_points, g);
  if (report) {
    report->iterations = iterations;
    report->reduced_samples = h.sample_count();
    report->min_spacing = h.min_value();
  }
  return g;
}

}  // namespace offsetmesh::data_input
