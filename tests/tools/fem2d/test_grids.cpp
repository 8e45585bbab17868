#include "tests/tools/fem2d/test_grids.hpp"

#include <cmath>
#include <map>

#include "tools/fem2d/quadrature.hpp"

namespace offsetmesh::fem2d::test {

Grid square_grid(const SquareGridSpec& s) {
  Grid g;
  const int n = s.n;
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  const double hx = (s.x1 - s.x0) / n, hy = (s.y1 - s.y0) / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) g.nodes.push_back({s.x0 + i * hx, s.y0 + j * hy});
  std::vector<int> cell_material(n * n, 0);  // 0: removed
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 c{s.x0 + (i + 0.5) * hx, s.y0 + (j + 0.5) * hy};
      const bool in_hole = s.hole_lo < s.hole_hi && c.x > s.hole_lo && c.x < s.hole_hi && c.y > s.hole_lo && c.y < s.hole_hi;
      cell_material[j * n + i] = in_hole ? 0 : (s.material ? s.material(c) : 1);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int m = cell_material[j * n + i];
      if (!m) continue;
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (!s.alternate_diagonals || (i + j) % 2 == 0) {
        g.triangles.push_back({a, b, c});
        g.triangles.push_back({a, c, d});
      } else {
        g.triangles.push_back({a, b, d});
        g.triangles.push_back({b, c, d});
      }
      g.triangle_material.push_back(m);
      g.triangle_material.push_back(m);
    }
  g.triangle_region = g.triangle_material;
  g.materials = {{1, "a"}, {2, "b"}};
  g.regions = {{1, "a"}, {2, "b"}};
  g.groups = {{bottom, "bottom"}, {right, "right"}, {top, "top"}, {left, "left"}};
  if (s.hole_lo < s.hole_hi) g.groups.push_back({hole, "hole"});
  // Edges with one triangle are boundary; edges between two materials are interface (group 0).
  auto mat = [&](int i, int j) { return i < 0 || j < 0 || i >= n || j >= n ? 0 : cell_material[j * n + i]; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= n; ++i) {  // vertical edges x = i
      const int l = mat(i - 1, j), r = mat(i, j);
      if (l == r) continue;
      const int group = l && r ? 0 : (i == 0 ? left : i == n ? right : hole);
      g.boundary_edges.push_back({id(i, j), id(i, j + 1), group});
    }
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i < n; ++i) {  // horizontal edges y = j
      const int b = mat(i, j - 1), t = mat(i, j);
      if (b == t) continue;
      const int group = b && t ? 0 : (j == 0 ? bottom : j == n ? top : hole);
      g.boundary_edges.push_back({id(i, j), id(i + 1, j), group});
    }
  // Drop nodes no triangle uses (inside the hole) and renumber.
  std::vector<int> used(g.nodes.size(), -1);
  int next = 0;
  for (const Triangle& t : g.triangles)
    for (int v : t)
      if (used[v] < 0) used[v] = next++;
  if (next != static_cast<int>(g.nodes.size())) {
    std::vector<Vec2> nodes(next);
    for (std::size_t i = 0; i < g.nodes.size(); ++i)
      if (used[i] >= 0) nodes[used[i]] = g.nodes[i];
    g.nodes = nodes;
    for (Triangle& t : g.triangles)
      for (int& v : t) v = used[v];
    for (GroupedEdge& e : g.boundary_edges) {
      e.a = used[e.a];
      e.b = used[e.b];
    }
  }
  return g;
}

ScalarExpr expr(const std::string& text) {
  ScalarExpr e;
  e.expr = text;
  e.is_constant = false;
  return e;
}

ScalarExpr constant(double v) {
  ScalarExpr e;
  e.constant = v;
  e.is_constant = true;
  e.expr = std::to_string(v);
  return e;
}

MaterialProps material(int id, const std::string& name, double k, double c, double omega, double Ta) {
  MaterialProps m;
  m.id = id;
  m.name = name;
  m.k[0] = m.k[3] = k;
  m.k[1] = m.k[2] = 0;
  m.c = c;
  m.omega = omega;
  m.Ta = Ta;
  return m;
}

BoundaryCondition dirichlet(int group, const ScalarExpr& T0) {
  BoundaryCondition b;
  b.group = group;
  b.type = BcType::dirichlet;
  b.value = T0;
  return b;
}

BoundaryCondition neumann(int group, const ScalarExpr& q0) {
  BoundaryCondition b = dirichlet(group, q0);
  b.type = BcType::neumann;
  return b;
}

BoundaryCondition robin(int group, const ScalarExpr& h, const ScalarExpr& Tamb) {
  BoundaryCondition b;
  b.group = group;
  b.type = BcType::robin;
  b.h = h;
  b.Tamb = Tamb;
  return b;
}

Source area_source(const std::string& material, const ScalarExpr& s) {
  Source src;
  src.type = SourceType::area;
  src.material = material;
  src.strength = s;
  return src;
}

SystemFile system_with(std::vector<MaterialProps> materials, std::vector<BoundaryCondition> bcs, std::vector<Source> sources) {
  SystemFile s;
  s.materials = std::move(materials);
  s.groups = {{bottom, "bottom"}, {right, "right"}, {top, "top"}, {left, "left"}, {hole, "hole"}};
  for (BoundaryCondition& b : bcs)
    for (const BoundaryGroup& g : s.groups)
      if (g.id == b.group) b.group_name = g.name;
  s.boundary_conditions = std::move(bcs);
  s.sources = std::move(sources);
  s.physics_resolution = 1;
  return s;
}

ErrorNorms error_norms(const Grid& grid, const std::vector<double>& T, const std::function<double(Vec2, int)>& u,
                       const std::function<Vec2(Vec2, int)>& grad_u) {
  double l2 = 0, h1 = 0;
  for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
    const Triangle& t = grid.triangles[e];
    const Vec2 p0 = grid.nodes[t[0]], p1 = grid.nodes[t[1]], p2 = grid.nodes[t[2]];
    const double a2 = orient2d(p0, p1, p2);
    const Vec2 gh{((p1.y - p2.y) * T[t[0]] + (p2.y - p0.y) * T[t[1]] + (p0.y - p1.y) * T[t[2]]) / a2,
                  ((p2.x - p1.x) * T[t[0]] + (p0.x - p2.x) * T[t[1]] + (p1.x - p0.x) * T[t[2]]) / a2};
    const int m = grid.triangle_material[e];
    for (const TrianglePoint& q : triangle_rule_degree5()) {
      const Vec2 x = p0 * q.l0 + p1 * q.l1 + p2 * q.l2;
      const double th = T[t[0]] * q.l0 + T[t[1]] * q.l1 + T[t[2]] * q.l2;
      const double w = q.w * 0.5 * a2;
      const double d = u(x, m) - th;
      const Vec2 dg = grad_u(x, m) - gh;
      l2 += w * d * d;
      h1 += w * dot(dg, dg);
    }
  }
  return {std::sqrt(l2), std::sqrt(h1)};
}

std::vector<double> observed_rates(const std::vector<double>& errors) {
  std::vector<double> r;
  for (std::size_t i = 1; i < errors.size(); ++i) r.push_back(std::log2(errors[i - 1] / errors[i]));
  return r;
}

}  // namespace offsetmesh::fem2d::test
