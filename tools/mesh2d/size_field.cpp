#include "tools/mesh2d/size_field.hpp"


#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <utility>

#include "libcommon/number_text.hpp"
#include "libcommon/error.hpp"
#include "libcommon/expression.hpp"
#include "tools/mesh2d/triangulate.hpp"

namespace offsetmesh::mesh2d {

namespace {

// Barycentric coordinates within this (relative) tolerance below zero still count as inside, so
// that points on a shared edge are found in either neighbour without falling to the nearest search.
constexpr double inside_tolerance = 1e-12;
// About this many triangles per bucket-grid cell on average.
constexpr double triangles_per_cell = 1.0;
// Steps of the walk from the previous query's triangle before falling back to the bucket grid.
constexpr int max_walk_steps = 12;

// Closest point to p on segment ab, as the parameter t in [0, 1].
double closest_parameter(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  return len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// P1SizeField

P1SizeField::P1SizeField(std::vector<Vec2> nodes, std::vector<Triangle> triangles, std::vector<double> values)
    : nodes_(std::move(nodes)), triangles_(std::move(triangles)), values_(std::move(values)) {
  check_triangulation();
  size_bucket_grid();
  note_if_constant();
  find_neighbours();
  fill_bucket_grid();
}

void P1SizeField::check_triangulation() {
  require(!triangles_.empty(), "size field: the background triangulation has no triangles");
  require(values_.size() == nodes_.size(), "size field: one value per node is required");
  for (const Triangle& t : triangles_)
    for (int v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= nodes_.size()) throw InputError("size field: triangle node index out of range");
  for (const Triangle& t : triangles_)
    for (int v : t) box_.add(nodes_[v]);
}

// Bucket grid: square-ish cells, about one triangle per cell.
void P1SizeField::size_bucket_grid() {
  const double w = std::max(box_.width(), 1e-300), h = std::max(box_.height(), 1e-300);
  const double cells = std::max(1.0, static_cast<double>(triangles_.size()) / triangles_per_cell);
  const double cell = std::sqrt(w * h / cells);
  nx_ = std::clamp(static_cast<int>(std::ceil(w / cell)), 1, 1 << 14);
  ny_ = std::clamp(static_cast<int>(std::ceil(h / cell)), 1, 1 << 14);
  cell_w_ = w / nx_;
  cell_h_ = h / ny_;
}

// The cells triangle t's box covers that the triangle actually meets (box-triangle separating axis
// on the three edge normals), so long thin background triangles do not fill the whole grid.
template <class Visit>
void P1SizeField::for_each_cell_met(int t, Visit&& visit) const {
  const Vec2 a = nodes_[triangles_[t][0]], b = nodes_[triangles_[t][1]], c = nodes_[triangles_[t][2]];
  BoundingBox tb;
  tb.add(a); tb.add(b); tb.add(c);
  const int x0 = std::clamp(static_cast<int>((tb.min.x - box_.min.x) / cell_w_), 0, nx_ - 1);
  const int x1 = std::clamp(static_cast<int>((tb.max.x - box_.min.x) / cell_w_), 0, nx_ - 1);
  const int y0 = std::clamp(static_cast<int>((tb.min.y - box_.min.y) / cell_h_), 0, ny_ - 1);
  const int y1 = std::clamp(static_cast<int>((tb.max.y - box_.min.y) / cell_h_), 0, ny_ - 1);
  const bool small = (x1 - x0 + 1) * (y1 - y0 + 1) <= 4;
  const Vec2 corners[3] = {a, b, c};
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      bool meets = true;
      if (!small) {
        const double cx0 = box_.min.x + ix * cell_w_, cy0 = box_.min.y + iy * cell_h_;
        const Vec2 box_corners[4] = {{cx0, cy0}, {cx0 + cell_w_, cy0}, {cx0, cy0 + cell_h_}, {cx0 + cell_w_, cy0 + cell_h_}};
        for (int e = 0; e < 3 && meets; ++e) {
          const Vec2 p = corners[e], q = corners[(e + 1) % 3], r = corners[(e + 2) % 3];
          const double side = orient2d(p, q, r);
          // The cell lies strictly on the far side of edge pq from r: separated.
          bool all_out = true;
          for (const Vec2& bc : box_corners) {
            const double o = orient2d(p, q, bc);
            if (side > 0 ? o >= 0 : o <= 0) { all_out = false; break; }
          }
          if (all_out) meets = false;
        }
      }
      if (meets) visit(iy * nx_ + ix);
    }
}

// Triangle adjacency by sorting directed edge keys.
void P1SizeField::find_neighbours() {
  neighbours_.assign(triangles_.size() * 3, -1);
  struct EdgeRef { std::uint64_t key; int slot; };
  std::vector<EdgeRef> refs;
  refs.reserve(triangles_.size() * 3);
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = triangles_[t][(k + 1) % 3], b = triangles_[t][(k + 2) % 3];
      if (a > b) std::swap(a, b);
      refs.push_back({(static_cast<std::uint64_t>(a) << 32) | b, 3 * t + k});
    }
  std::sort(refs.begin(), refs.end(), [](const EdgeRef& x, const EdgeRef& y) { return x.key < y.key; });
  for (std::size_t i = 0; i + 1 < refs.size(); ++i)
    if (refs[i].key == refs[i + 1].key) {
      neighbours_[refs[i].slot] = refs[i + 1].slot / 3;
      neighbours_[refs[i + 1].slot] = refs[i].slot / 3;
      ++i;
    }
}

// Two passes over the cells each triangle meets: count, then fill (CSR).
void P1SizeField::fill_bucket_grid() {
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t) for_each_cell_met(t, [&](int c) { ++cell_start_[c + 1]; });
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_triangles_.resize(cell_start_.back());
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t) for_each_cell_met(t, [&](int c) { cell_triangles_[fill[c]++] = t; });
}

bool P1SizeField::barycentric_in(int t, Vec2 p, double l[3]) const {
  const Vec2 a = nodes_[triangles_[t][0]], b = nodes_[triangles_[t][1]], c = nodes_[triangles_[t][2]];
  const double area = orient2d(a, b, c);
  if (area == 0) {
    l[0] = l[1] = l[2] = -1;  // degenerate: contains nothing; the walk steps on
    return false;
  }
  l[0] = orient2d(p, b, c) / area;
  l[1] = orient2d(a, p, c) / area;
  l[2] = 1.0 - l[0] - l[1];
  return l[0] >= -inside_tolerance && l[1] >= -inside_tolerance && l[2] >= -inside_tolerance;
}

int P1SizeField::nearest_triangle(Vec2 p, int cx, int cy) const {
  double best = std::numeric_limits<double>::infinity();
  int best_t = -1;
  const double ring_step = std::min(cell_w_, cell_h_);
  const int max_ring = std::max(nx_, ny_);
  for (int r = 0; r <= max_ring; ++r) {
    // Triangles only in cells of ring >= r are at least (r - 1) * ring_step from p (see header).
    if (best_t >= 0 && (r - 1) * ring_step > best) break;
    for (int iy = cy - r; iy <= cy + r; ++iy) {
      if (iy < 0 || iy >= ny_) continue;
      const bool edge_row = (iy == cy - r || iy == cy + r);
      for (int ix = cx - r; ix <= cx + r; ix += (edge_row ? 1 : 2 * r)) {
        if (ix >= 0 && ix < nx_) {
          const int c = iy * nx_ + ix;
          for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            const int t = cell_triangles_[k];
            const Vec2 a = nodes_[triangles_[t][0]], b = nodes_[triangles_[t][1]], cc = nodes_[triangles_[t][2]];
            double l[3];
            double d;
            if (barycentric_in(t, p, l)) {
              d = 0;
            } else {
              d = std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, cc), point_segment_distance(p, cc, a)});
            }
            if (d < best) { best = d; best_t = t; }
          }
        }
        if (r == 0) break;
      }
    }
  }
  return best_t;
}

int P1SizeField::walk_from_hint(Vec2 p, double l[3]) const {
  int t = hint_.load(std::memory_order_relaxed);
  if (t < 0 || t >= static_cast<int>(triangles_.size())) t = 0;
  for (int step = 0; step < max_walk_steps; ++step) {
    if (barycentric_in(t, p, l)) return t;
    // Cross the edge opposite the most negative barycentric coordinate.
    int k = 0;
    if (l[1] < l[k]) k = 1;
    if (l[2] < l[k]) k = 2;
    const int next = neighbours_[3 * t + k];
    if (next < 0) return -1;  // p is beyond the hull on this side: leave it to the grid
    t = next;
  }
  return -1;
}

int P1SizeField::locate(Vec2 p, double l[3]) const {
  if (const int t = walk_from_hint(p, l); t >= 0) {
    hint_.store(t, std::memory_order_relaxed);
    l[0] = std::max(l[0], 0.0); l[1] = std::max(l[1], 0.0); l[2] = std::max(l[2], 0.0);
    const double s = l[0] + l[1] + l[2];
    l[0] /= s; l[1] /= s; l[2] /= s;
    return t;
  }
  const int cx = std::clamp(static_cast<int>(std::floor((p.x - box_.min.x) / cell_w_)), 0, nx_ - 1);
  const int cy = std::clamp(static_cast<int>(std::floor((p.y - box_.min.y) / cell_h_)), 0, ny_ - 1);
  const int c = cy * nx_ + cx;
  for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
    if (barycentric_in(cell_triangles_[k], p, l)) {
      l[0] = std::max(l[0], 0.0); l[1] = std::max(l[1], 0.0); l[2] = std::max(l[2], 0.0);
      const double s = l[0] + l[1] + l[2];
      l[0] /= s; l[1] /= s; l[2] /= s;
      hint_.store(cell_triangles_[k], std::memory_order_relaxed);
      return cell_triangles_[k];
    }
  const int t = nearest_triangle(p, cx, cy);
  // Barycentric coordinates of the nearest point of t to p.
  const Vec2 v[3] = {nodes_[triangles_[t][0]], nodes_[triangles_[t][1]], nodes_[triangles_[t][2]]};
  if (barycentric_in(t, p, l)) return t;
  double best = std::numeric_limits<double>::infinity();
  for (int e = 0; e < 3; ++e) {
    const Vec2 a = v[e], b = v[(e + 1) % 3];
    const double s = closest_parameter(p, a, b);
    const double d = distance(p, a + (b - a) * s);
    if (d < best) {
      best = d;
      l[e] = 1 - s; l[(e + 1) % 3] = s; l[(e + 2) % 3] = 0;
    }
  }
  return t;
}

// A uniform field (the geometric field of a uniformly split boundary) needs no location.
void P1SizeField::note_if_constant() {
  constant_.reset();
  if (std::all_of(values_.begin(), values_.end(), [&](double v) { return v == values_.front(); })) constant_ = values_.front();
}

void P1SizeField::replace_values(std::vector<double> values) {
  require(values.size() == nodes_.size(), "size field: one value per node is required");
  values_ = std::move(values);
  note_if_constant();
}

double P1SizeField::size_at(Vec2 p) const {
  if (constant_) return *constant_;
  double l[3];
  const int t = locate(p, l);
  const Triangle& tri = triangles_[t];
  return l[0] * values_[tri[0]] + l[1] * values_[tri[1]] + l[2] * values_[tri[2]];
}

// ---------------------------------------------------------------------------------------------
// Geometric field: the boundary nodes' CDT carrying the local boundary spacing.

std::unique_ptr<GeometricSizeField> make_geometric_background(const BoundaryFile& boundary) {
  return make_geometric_background(boundary, triangulate_boundary(boundary));
}

std::unique_ptr<GeometricSizeField> make_geometric_background(const BoundaryFile& boundary, BoundaryTriangulation bt) {
  const std::size_t n = bt.nodes.size();
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  std::size_t input = 0;
  // Loops: the file's spacing where given, else the mean of the two attached segment lengths.
  for (std::size_t li = 0; li < boundary.loops.size(); ++li) {
    const BoundaryLoop& loop = boundary.loops[li];
    const std::size_t m = loop.points.size();
    for (std::size_t i = 0; i < m; ++i, ++input) {
      double s;
      if (loop.spacing.size() == m && loop.spacing[i] > 0 && std::isfinite(loop.spacing[i])) {
        s = loop.spacing[i];
      } else {
        s = 0.5 * (distance(loop.points[i], loop.points[(i + 1) % m]) + distance(loop.points[i], loop.points[(i + m - 1) % m]));
      }
      sum[bt.input_to_node[input]] += s;
      ++count[bt.input_to_node[input]];
    }
  }
  // Slits: mean of the attached segment lengths (one at an end).
  for (const BoundarySlit& slit : boundary.slits) {
    const std::size_t m = slit.points.size();
    for (std::size_t i = 0; i < m; ++i, ++input) {
      double total = 0;
      int k = 0;
      if (i > 0) { total += distance(slit.points[i], slit.points[i - 1]); ++k; }
      if (i + 1 < m) { total += distance(slit.points[i], slit.points[i + 1]); ++k; }
      if (k > 0) {
        sum[bt.input_to_node[input]] += total / k;
        ++count[bt.input_to_node[input]];
      }
    }
  }
  // Fixed nodes carry no spacing of their own: they take the inverse-distance mean of their
  // neighbours in the background mesh that have one, so they do not change the field's scale.
  std::vector<double> value(n, 0.0);
  std::vector<char> known(n, 0);
  for (std::size_t v = 0; v < n; ++v)
    if (count[v] > 0) { value[v] = sum[v] / count[v]; known[v] = 1; }
  std::vector<std::vector<int>> neighbours(n);
  for (const Triangle& t : bt.triangles)
    for (int e = 0; e < 3; ++e) neighbours[t[e]].push_back(t[(e + 1) % 3]), neighbours[t[(e + 1) % 3]].push_back(t[e]);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t v = 0; v < n; ++v) {
      if (known[v]) continue;
      double wsum = 0, vsum = 0;
      for (int u : neighbours[v])
        if (known[u]) {
          const double w = 1.0 / std::max(distance(bt.nodes[v], bt.nodes[u]), 1e-300);
          wsum += w;
          vsum += w * value[u];
        }
      if (wsum > 0) { value[v] = vsum / wsum; known[v] = 1; changed = true; }
    }
  }
  for (std::size_t v = 0; v < n; ++v)
    if (!known[v] || !(value[v] > 0))  // the message only on failure: this runs once per boundary node
      throw InputError(region_label(boundary) + ": boundary node at " + point_text(bt.nodes[v], 10) +
                       " has no positive spacing (zero-length segments?)");
  return std::make_unique<GeometricSizeField>(std::move(bt.nodes), std::move(bt.triangles), std::move(value),
                                              std::move(bt.in_region));
}

std::unique_ptr<SizeField> make_geometric_size_field(const BoundaryFile& boundary) {
  return make_geometric_background(boundary);
}

// ---------------------------------------------------------------------------------------------
// Density file field.

namespace {

void check_density(const DensityField& density) {
  require(density.h.size() == density.nodes.size(), "density field: " + std::to_string(density.h.size()) +
                                                        " values of h for " + std::to_string(density.nodes.size()) + " nodes");
  require(!density.triangles.empty(), "density field: no triangles");
  for (std::size_t i = 0; i < density.h.size(); ++i)
    require(density.h[i] > 0 && std::isfinite(density.h[i]),
            "density field: node " + std::to_string(i) + " has h = " + std::to_string(density.h[i]) + "; h must be > 0");
}

// limit_gradation on nodal values h over (nodes, triangles), in place.
void limit_gradation_of(const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles, std::vector<double>& h,
                        double gradation) {
  require(gradation >= 1.0 && std::isfinite(gradation), "gradation limit must be >= 1, got " + std::to_string(gradation));
  const std::size_t n = nodes.size();
  if (h.size() != n) return;
  const double slope = gradation - 1.0;
  // Edges from the triangles, as sorted unique pairs, in CSR form.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(triangles.size() * 6);
  for (const Triangle& t : triangles)
    for (int e = 0; e < 3; ++e) {
      edges.emplace_back(t[e], t[(e + 1) % 3]);
      edges.emplace_back(t[(e + 1) % 3], t[e]);
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<std::size_t> start(n + 1, 0);
  for (const auto& e : edges) ++start[e.first + 1];
  for (std::size_t i = 1; i <= n; ++i) start[i] += start[i - 1];
  // Dijkstra from every node at once, keyed by h: the smallest sizes propagate first.
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (std::size_t i = 0; i < n; ++i) queue.emplace(h[i], static_cast<int>(i));
  std::vector<char> done(n, 0);
  while (!queue.empty()) {
    const auto [hi, i] = queue.top();
    queue.pop();
    if (done[i] || hi > h[i]) continue;
    done[i] = 1;
    for (std::size_t k = start[i]; k < start[i + 1]; ++k) {
      const int j = edges[k].second;
      const double limit = hi + slope * distance(nodes[i], nodes[j]);
      if (limit < h[j]) {
        h[j] = limit;
        queue.emplace(limit, j);
      }
    }
  }
}

// The boundary seeding of make_graded_density_field, with a locator on the density's triangulation.
void seed_with(const P1SizeField& locator, std::vector<double>& h, const P1SizeField& boundary_spacing, double slope) {
  const auto& nodes = boundary_spacing.nodes();
  const auto& spacing = boundary_spacing.values();
  const auto& density_nodes = locator.nodes();
  for (std::size_t b = 0; b < nodes.size(); ++b) {
    double l[3];
    const Triangle& t = locator.triangles()[locator.locate(nodes[b], l)];
    for (int k = 0; k < 3; ++k)
      h[t[k]] = std::min(h[t[k]], spacing[b] + slope * distance(nodes[b], density_nodes[t[k]]));
  }
}

}  // namespace

std::unique_ptr<SizeField> make_density_size_field(const DensityField& density) {
  check_density(density);
  return std::make_unique<P1SizeField>(density.nodes, density.triangles, density.h);
}

DensityField limit_gradation(DensityField density, double gradation) {
  limit_gradation_of(density.nodes, density.triangles, density.h, gradation);
  return density;
}

std::unique_ptr<P1SizeField> make_graded_density_field(const DensityField& density, double gradation,
                                                       const P1SizeField* boundary_spacing) {
  check_density(density);
  auto field = std::make_unique<P1SizeField>(density.nodes, density.triangles, density.h);
  std::vector<double> h = density.h;
  if (boundary_spacing != nullptr) seed_with(*field, h, *boundary_spacing, gradation - 1.0);
  limit_gradation_of(field->nodes(), field->triangles(), h, gradation);
  field->replace_values(std::move(h));
  return field;
}

// ---------------------------------------------------------------------------------------------
// Expression field.

namespace {

class ExpressionSizeField : public SizeField {
 public:
  explicit ExpressionSizeField(const std::string& expression)
      : expression_(expression, "size expression (--size-expr, of x and y, e.g. \"0.01 + 0.1*x\")") {}

  double size_at(Vec2 p) const override {
    const double h = expression_(p.x, p.y);
    if (!(h > 0))
      throw InputError("size expression \"" + expression_.text() + "\" gives h = " + std::to_string(h) + " at " +
                       point_text(p, 10) + "; the size must be positive and finite over the region");
    return h;
  }

 private:
  Expression expression_;  // not thread-safe, as SizeField users already assume (one field per thread)
};

class ClampedSizeField : public SizeField {
 public:
  ClampedSizeField(std::unique_ptr<SizeField> inner, double min_size, double max_size)
      : inner_(std::move(inner)), min_(min_size), max_(max_size) {}
  double size_at(Vec2 p) const override { return std::clamp(inner_->size_at(p), min_, max_); }

 private:
  std::unique_ptr<SizeField> inner_;
  double min_, max_;
};

}  // namespace

std::unique_ptr<SizeField> make_expression_size_field(const std::string& expression) {
  return std::make_unique<ExpressionSizeField>(expression);
}

std::unique_ptr<SizeField> make_clamped_size_field(std::unique_ptr<SizeField> inner, double min_size, double max_size) {
  require(inner != nullptr, "clamped size field: no inner field");
  require(min_size > 0 && min_size <= max_size, "clamped size field: need 0 < min_size <= max_size");
  return std::make_unique<ClampedSizeField>(std::move(inner), min_size, max_size);
}

// ---------------------------------------------------------------------------------------------
// Blend and estimate.

double BlendedSize::at(Vec2 p, int layer) const {
  double h;
  if (physics == nullptr) {
    h = geometric->size_at(p);
  } else {
    // Only the fields with a nonzero weight are evaluated (Wg = 0 after layer 1 by default).
    const double wg = layer <= 1 ? geometry_weight_first_layer : geometry_weight_later;
    h = wg >= 1.0 ? geometric->size_at(p)
        : wg <= 0.0 ? physics->size_at(p)
                    : wg * geometric->size_at(p) + (1.0 - wg) * physics->size_at(p);
  }
  if (max_size && *max_size > 0) h = std::min(h, *max_size);
  return h;
}

double estimate_triangle_count(const GeometricSizeField& background, const BlendedSize& size) {
  // Equilateral triangle of edge h has area sqrt(3)/4 h^2.
  constexpr double equilateral_area_factor = 0.4330127018922193;
  constexpr int subdivisions = 4;  // 4 x 4 = 16 sub-triangles per background triangle
  const auto& nodes = background.nodes();
  double total = 0;
  for (std::size_t t = 0; t < background.triangles().size(); ++t) {
    if (!background.in_region()[t]) continue;
    const Triangle& tri = background.triangles()[t];
    const Vec2 a = nodes[tri[0]], b = nodes[tri[1]], c = nodes[tri[2]];
    const double sub_area = std::fabs(orient2d(a, b, c)) * 0.5 / (subdivisions * subdivisions);
    const Vec2 u = (b - a) / subdivisions, v = (c - a) / subdivisions;
    for (int i = 0; i < subdivisions; ++i)
      for (int j = 0; i + j < subdivisions; ++j) {
        // Upward sub-triangle (i, j), and the downward one beside it when it exists.
        const Vec2 up = a + u * (i + 1.0 / 3) + v * (j + 1.0 / 3);
        const double h1 = size.at(up, 2);
        total += sub_area / (equilateral_area_factor * h1 * h1);
        if (i + j + 1 < subdivisions) {
          const Vec2 down = a + u * (i + 2.0 / 3) + v * (j + 2.0 / 3);
          const double h2 = size.at(down, 2);
          total += sub_area / (equilateral_area_factor * h2 * h2);
        }
      }
  }
  return total;
}

}  // namespace offsetmesh::mesh2d
