#include "tools/data_input/boundary_resampling.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "formats/density_file.hpp"
#include "libcommon/size_field.hpp"
#include "tools/data_input/boundary_model.hpp"

namespace offsetmesh::data_input {

DensityNodes read_density_nodes(const std::string& path) {
  const DensityField density = read_density_file(path);
  const std::vector<char> on_boundary = boundary_nodes(density.nodes.size(), density.triangles);
  DensityNodes nodes;
  for (std::size_t i = 0; i < density.nodes.size(); ++i)
    (on_boundary[i] ? nodes.boundary : nodes.interior).push_back({density.nodes[i], density.h[i]});
  return nodes;
}

std::vector<SpacingSample> density_boundary_samples(const std::string& path) { return read_density_nodes(path).boundary; }

namespace {

// A chord of a piece's fine polyline, between arc lengths s0 < s1.
struct Chord {
  const Curve* curve;
  double s0, s1;
  Vec2 a, b;
};

// Distance from p to the exact curve between arc lengths lo and hi (golden-section search: the
// bracket spans a few chords of a polyline that follows the curve closely, where the distance has
// one minimum).
double distance_to_curve(const Curve& curve, Vec2 p, double lo, double hi) {
  constexpr double inv_phi = 0.6180339887498949;
  constexpr int steps = 60;  // shrinks the bracket by 0.618^60 ~ 3e-13
  double x1 = hi - inv_phi * (hi - lo), x2 = lo + inv_phi * (hi - lo);
  double f1 = distance(p, curve.point_at(x1)), f2 = distance(p, curve.point_at(x2));
  for (int k = 0; k < steps; ++k) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - inv_phi * (hi - lo);
      f1 = distance(p, curve.point_at(x1));
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + inv_phi * (hi - lo);
      f2 = distance(p, curve.point_at(x2));
    }
  }
  return std::min({f1, f2, distance(p, curve.point_at(lo)), distance(p, curve.point_at(hi))});
}

}  // namespace

std::vector<SpacingSample> samples_on_pieces(const BoundaryModel& model, const std::vector<SpacingSample>& candidates) {
  std::vector<SpacingSample> found;
  if (candidates.empty() || model.pieces.empty()) return found;
  const BoundingBox box = model_bounding_box(model);
  const double h0 = box.largest_extent() / std::max(1, model.boundary_resolution);
  if (!(h0 > 0)) return found;
  // Each curved piece as a polyline of chords at most h0/16 long (at least 32 per piece): its
  // sagitta, R (1 - cos(theta/2)) for a chord of angle theta on a circle of radius R, stays below
  // 0.5% of R and of h0/16, so the chords find every node near the curve.
  constexpr double chords_per_h0 = 16;
  constexpr int min_chords = 32;
  std::vector<Chord> chords;
  for (const Piece& piece : model.pieces) {
    const Curve& curve = *piece.curve;
    const double length = curve.length();
    if (!(length > 0)) continue;
    // A straight piece is its own chord, cut at most h0 long so that each chord meets a few cells.
    const int n = curve.is_straight() ? std::max(1, int(std::ceil(length / h0)))
                                      : std::max(min_chords, int(std::ceil(chords_per_h0 * length / h0)));
    Vec2 a = curve.point_at(0);
    for (int k = 1; k <= n; ++k) {
      const double s1 = length * k / n;
      const Vec2 b = curve.point_at(s1);
      chords.push_back({&curve, length * (k - 1) / n, s1, a, b});
      a = b;
    }
  }
  // Uniform grid of cell h0; each chord is entered in every cell its box, widened by the largest
  // search radius (h0 / 2: candidates have h < h0), meets, so a candidate looks in its own cell.
  const double cell = h0, reach = 0.5 * h0;
  auto key = [&](long long ix, long long iy) { return ix * 2654435761LL + iy; };
  auto index = [&](double v, double origin) { return (long long)std::floor((v - origin) / cell); };
  std::unordered_map<long long, std::vector<int>> grid;
  for (std::size_t c = 0; c < chords.size(); ++c) {
    const Chord& ch = chords[c];
    const long long x0 = index(std::min(ch.a.x, ch.b.x) - reach, box.min.x), x1 = index(std::max(ch.a.x, ch.b.x) + reach, box.min.x);
    const long long y0 = index(std::min(ch.a.y, ch.b.y) - reach, box.min.y), y1 = index(std::max(ch.a.y, ch.b.y) + reach, box.min.y);
    for (long long ix = x0; ix <= x1; ++ix)
      for (long long iy = y0; iy <= y1; ++iy) grid[key(ix, iy)].push_back(int(c));
  }
  for (const auto& [p, h] : candidates) {
    if (!(h < h0)) continue;
    const auto it = grid.find(key(index(p.x, box.min.x), index(p.y, box.min.y)));
    if (it == grid.end()) continue;
    const double tolerance = on_curve_fraction * h;
    for (int c : it->second) {
      const Chord& ch = chords[c];
      // The chord is within a sagitta of the curve; half an h is far more than any sagitta here.
      if (point_segment_distance(p, ch.a, ch.b) > 0.5 * h) continue;
      const double ds = ch.s1 - ch.s0;
      const double lo = std::max(0.0, ch.s0 - ds), hi = std::min(ch.curve->length(), ch.s1 + ds);
      if (distance_to_curve(*ch.curve, p, lo, hi) <= tolerance) {
        found.push_back({p, h});
        break;
      }
    }
  }
  return found;
}

}  // namespace offsetmesh::data_input
