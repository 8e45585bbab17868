#include "tools/mesh2d/size_field.hpp"


#include <algorithm>
#include <cmath>
#include <utility>

#include "libcommon/number_text.hpp"
#include "libcommon/error.hpp"
#include "libcommon/expression.hpp"
#include "tools/mesh2d/triangulate.hpp"

namespace offsetmesh::mesh2d {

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

// The boundary seeding of make_graded_density_field, with the density's locator: the nodes it
// lowered, in order.
std::vector<int> seed_with(const TriangleLocator& locator, std::vector<double>& h, const P1SizeField& boundary_spacing,
                           double slope) {
  const auto& nodes = boundary_spacing.nodes();
  const auto& spacing = boundary_spacing.values();
  const auto& density_nodes = locator.nodes();
  std::vector<int> lowered;
  for (std::size_t b = 0; b < nodes.size(); ++b) {
    const Triangle& t = locator.triangles()[locator.locate(nodes[b]).triangle];
    for (int k = 0; k < 3; ++k) {
      const double seeded = spacing[b] + slope * distance(nodes[b], density_nodes[t[k]]);
      if (seeded < h[t[k]]) {
        h[t[k]] = seeded;
        lowered.push_back(t[k]);
      }
    }
  }
  return lowered;
}

}  // namespace

std::unique_ptr<SizeField> make_density_size_field(const DensityField& density) {
  check_density(density);
  return std::make_unique<P1SizeField>(density.nodes, density.triangles, density.h);
}

std::unique_ptr<P1SizeField> make_graded_density_field(const DensityField& density, double slope,
                                                       const P1SizeField* boundary_spacing) {
  check_density(density);
  require(std::isfinite(slope) && slope >= 0, "gradation slope must be >= 0, got " + std::to_string(slope));
  auto field = std::make_unique<P1SizeField>(density.nodes, density.triangles, density.h);
  if (boundary_spacing == nullptr || slope == 0) return field;
  std::vector<double> h = density.h;
  const std::vector<int> lowered = seed_with(field->field().locator(), h, *boundary_spacing, slope);
  propagate_gradation(field->nodes(), field->triangles(), h, slope, lowered);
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

void check_node_estimate(const std::string& label, const std::string& field, double estimated_triangles, double max_nodes) {
  const double estimated_nodes = 0.5 * estimated_triangles;
  if (std::isnan(estimated_nodes))
    throw InputError(label + ": " + field + " gives no node estimate (not a number): a size that is not a finite "
                     "positive number somewhere in the region");
  if (estimated_nodes > max_nodes)
    throw InputError(label + ": " + field + " asks for about " + number_text(estimated_nodes, 3) + " nodes (" +
                     number_text(estimated_triangles, 3) + " triangles), above --max-nodes " + number_text(max_nodes, 3) +
                     "; coarsen " + field + " or raise --max-nodes");
}

}  // namespace offsetmesh::mesh2d
