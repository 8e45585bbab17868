// Hand-made regions for the mesh2d tests and benchmark: square, disk, annulus, plate with holes,
// their boundaries discretised at a given size, and a stand-in node filler (hex lattice clipped to
// the region) for triangulation tests that must not depend on node deployment.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "formats/boundary_file.hpp"
#include "tools/mesh2d/node_deployment.hpp"

namespace offsetmesh::mesh2d::test {

using SizeFunction = std::function<double(Vec2)>;

// A closed polyline through `corners` (in order), each side split into pieces of about h(x).
inline std::vector<Vec2> discretise_polygon(const std::vector<Vec2>& corners, const SizeFunction& h) {
  std::vector<Vec2> points;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Vec2 a = corners[i], b = corners[(i + 1) % corners.size()];
    const double len = distance(a, b);
    // Integrate 1/h along the side to get the number of pieces, then place points at equal
    // increments of that integral (graded spacing).
    const int samples = 200;
    std::vector<double> cumulative(samples + 1, 0.0);
    for (int k = 0; k < samples; ++k) {
      const Vec2 m = a + (b - a) * ((k + 0.5) / samples);
      cumulative[k + 1] = cumulative[k] + (len / samples) / h(m);
    }
    const int pieces = std::max(1, static_cast<int>(std::lround(cumulative[samples])));
    points.push_back(a);
    int k = 0;
    for (int j = 1; j < pieces; ++j) {
      const double target = cumulative[samples] * j / pieces;
      while (cumulative[k + 1] < target) ++k;
      const double f = (target - cumulative[k]) / (cumulative[k + 1] - cumulative[k]);
      points.push_back(a + (b - a) * ((k + f) / samples));
    }
  }
  return points;
}

// A circle of radius r about c, with n points; clockwise when `clockwise`.
inline std::vector<Vec2> circle(Vec2 c, double r, int n, bool clockwise) {
  std::vector<Vec2> points;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n * (clockwise ? -1 : 1);
    points.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
  return points;
}

// A circle whose points are spaced by about h(x) along it.
inline std::vector<Vec2> graded_circle(Vec2 c, double r, const SizeFunction& h, bool clockwise) {
  const int samples = 720;
  std::vector<double> cumulative(samples + 1, 0.0);
  for (int k = 0; k < samples; ++k) {
    const double t = 2 * M_PI * (k + 0.5) / samples;
    cumulative[k + 1] = cumulative[k] + (2 * M_PI * r / samples) / h({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
  const int n = std::max(8, static_cast<int>(std::lround(cumulative[samples])));
  std::vector<Vec2> points;
  int k = 0;
  for (int j = 0; j < n; ++j) {
    const double target = cumulative[samples] * j / n;
    while (cumulative[k + 1] < target) ++k;
    const double f = cumulative[k + 1] > cumulative[k] ? (target - cumulative[k]) / (cumulative[k + 1] - cumulative[k]) : 0;
    const double t = 2 * M_PI * (k + f) / samples * (clockwise ? -1 : 1);
    points.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
  return points;
}

inline std::vector<Vec2> circle(Vec2 c, double r, double h, bool clockwise) {
  return circle(c, r, std::max(8, static_cast<int>(std::lround(2 * M_PI * r / h))), clockwise);
}

inline BoundaryLoop make_loop(std::vector<Vec2> points, bool outer, int group, long& next_id) {
  BoundaryLoop loop;
  loop.outer = outer;
  loop.points = std::move(points);
  const std::size_t n = loop.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    loop.point_ids.push_back(next_id++);
    loop.groups.push_back(group);
    // Local spacing as pre_process writes it: the mean of the two attached segment lengths.
    loop.spacing.push_back(0.5 * (distance(loop.points[i], loop.points[(i + 1) % n]) +
                                  distance(loop.points[i], loop.points[(i + n - 1) % n])));
  }
  return loop;
}

inline BoundaryFile make_boundary(std::vector<std::vector<Vec2>> loops) {
  BoundaryFile b;
  b.region_id = 1;
  b.region_name = "test";
  b.material = {1, "steel"};
  b.groups = {{1, "outer"}, {2, "holes"}};
  long next_id = 0;
  for (std::size_t i = 0; i < loops.size(); ++i) b.loops.push_back(make_loop(std::move(loops[i]), i == 0, i == 0 ? 1 : 2, next_id));
  b.area = 0;
  for (const BoundaryLoop& l : b.loops) b.area -= signed_area(l.points);  // outer CW (< 0), holes CCW (> 0)
  // Base spacing: the outer loop's mean segment length.
  const auto& outer = b.loops[0].points;
  double perimeter = 0;
  for (std::size_t i = 0; i < outer.size(); ++i) perimeter += distance(outer[i], outer[(i + 1) % outer.size()]);
  b.h0 = perimeter / outer.size();
  return b;
}

// Unit square [0,1]^2 with uniform spacing h (outer loop clockwise, as in the boundary file).
inline BoundaryFile square_region(double h) {
  return make_boundary({discretise_polygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}}, [h](Vec2) { return h; })});
}

inline BoundaryFile disk_region(double h) { return make_boundary({circle({0, 0}, 1.0, h, true)}); }

inline BoundaryFile annulus_region(double h) {
  return make_boundary({circle({0, 0}, 1.0, h, true), circle({0, 0}, 0.4, h, false)});
}

// The plate: [0,2] x [0,1] with two circular holes (radius 0.2 at (0.5,0.5), 0.15 at (1.4,0.5)).
inline BoundaryFile plate_region(const SizeFunction& h) {
  auto hole = [&](Vec2 c, double r) { return graded_circle(c, r, h, false); };
  return make_boundary({discretise_polygon({{0, 0}, {0, 1}, {2, 1}, {2, 0}}, h), hole({0.5, 0.5}, 0.2), hole({1.4, 0.5}, 0.15)});
}

inline BoundaryFile plate_region(double h) { return plate_region([h](Vec2) { return h; }); }

// Square [0,1]^2 with a square hole [0.4,0.6]^2 (the benchmark domain).
inline BoundaryFile square_with_hole_region(double h) {
  auto u = [h](Vec2) { return h; };
  return make_boundary({discretise_polygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}}, u),
                        discretise_polygon({{0.4, 0.4}, {0.6, 0.4}, {0.6, 0.6}, {0.4, 0.6}}, u)});
}

inline bool inside_region(const BoundaryFile& b, Vec2 p) {
  if (!point_in_polygon(p, b.loops[0].points)) return false;
  for (std::size_t i = 1; i < b.loops.size(); ++i)
    if (point_in_polygon(p, b.loops[i].points)) return false;
  return true;
}

// Boundary nodes in deploy_nodes() order, then a hex lattice of spacing h clipped to the region,
// keeping lattice points farther than 0.5 h from every boundary segment. O(N * B): small tests only.
inline std::vector<DeployedNode> lattice_nodes(const BoundaryFile& b, double h) {
  std::vector<DeployedNode> nodes;
  for (const BoundaryLoop& loop : b.loops)
    for (std::size_t i = 0; i < loop.points.size(); ++i)
      nodes.push_back({loop.points[i], NodeOrigin::boundary, 0, loop.point_ids[i]});
  for (const BoundarySlit& slit : b.slits)
    for (std::size_t i = 0; i < slit.points.size(); ++i)
      nodes.push_back({slit.points[i], NodeOrigin::boundary, 0, slit.point_ids.empty() ? -1 : slit.point_ids[i]});
  for (std::size_t i = 0; i < b.fixed_nodes.size(); ++i)
    nodes.push_back({b.fixed_nodes[i], NodeOrigin::fixed, 0, b.fixed_ids.empty() ? -1 : b.fixed_ids[i]});
  BoundingBox box;
  for (const BoundaryLoop& loop : b.loops)
    for (Vec2 p : loop.points) box.add(p);
  const double dy = h * std::sqrt(3.0) / 2;
  int row = 0;
  for (double y = box.min.y + 0.37 * dy; y < box.max.y; y += dy, ++row)
    for (double x = box.min.x + (row % 2 ? 0.5 * h : 0.0) + 0.13 * h; x < box.max.x; x += h) {
      const Vec2 p{x, y};
      if (!inside_region(b, p)) continue;
      double d = INFINITY;
      for (const BoundaryLoop& loop : b.loops)
        for (std::size_t i = 0; i < loop.points.size(); ++i)
          d = std::min(d, point_segment_distance(p, loop.points[i], loop.points[(i + 1) % loop.points.size()]));
      for (const BoundarySlit& slit : b.slits)
        for (std::size_t i = 0; i + 1 < slit.points.size(); ++i)
          d = std::min(d, point_segment_distance(p, slit.points[i], slit.points[i + 1]));
      if (d > 0.5 * h) nodes.push_back({p, NodeOrigin::layer, 1 + row, -1});
    }
  return nodes;
}

}  // namespace offsetmesh::mesh2d::test
