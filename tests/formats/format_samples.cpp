#include "tests/formats/format_samples.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace offsetmesh::test {

namespace {
const double third = 1.0 / 3.0;
const double tiny = std::numeric_limits<double>::denorm_min();
const double huge = std::numeric_limits<double>::max();
}  // namespace

GeometryFile sample_geometry() {
  GeometryFile g;
  g.source = "data/plate-with-hole.json";
  g.units = "mm";
  g.boundary_resolution = 85;
  g.physics_resolution = 40;
  g.h0 = 0.1 * third;
  // A unit square (outer) and a triangle hole; spacing per point.
  g.points = {{0, 0}, {0, 1}, {1, 1}, {1, 0}, {0.25, third}, {0.75, third}, {0.5, 2 * third}, {0.5, 0.5}};
  g.spacing = {0.1, 0.1, 0.1, 0.1, third * 0.1, third * 0.1, third * 0.1, 0.05};
  g.entities = {"rectangle 'plate'", "polyline 'hole'"};
  g.groups = {{1, "outer"}, {2, "hole wall"}};
  g.segments = {{0, 1, 1, 0}, {1, 2, 1, 0}, {2, 3, 1, 0}, {3, 0, 1, 0}, {4, 5, 2, 1}, {5, 6, 2, 1}, {6, 4, 2, 1}};
  RegionDef plate;
  plate.name = "plate";
  plate.material = "steel";
  plate.seed = Vec2{0.1, 0.9};
  plate.max_size = 0.2;
  RegionDef by_loop;
  by_loop.name = "frame";
  by_loop.material = "steel";
  by_loop.loop_entity = 0;
  g.regions = {plate, by_loop};
  g.default_material = "air";
  g.materials = {{2, "steel"}, {1, "air"}};
  g.holes = {{0.5, 0.45}};
  g.fixed_points = {7};
  g.convex_hull = true;
  return g;
}

BoundaryFile sample_boundary() {
  BoundaryFile b;
  b.region_id = 2;
  b.region_name = "plate \"A\"";  // a quote, to check string escaping
  b.material = {3, "steel"};
  b.h0 = 0.1;
  b.max_size = third;
  // Outer loop clockwise, hole counter-clockwise: the region is to the right of each segment.
  BoundaryLoop outer;
  outer.outer = true;
  outer.points = {{0, 0}, {0, 1}, {1, 1}, {1, -0.0}};
  outer.point_ids = {0, 1, 2, 3};
  outer.spacing = {0.1, 0.1, third, 0.1};
  outer.groups = {1, 1, 0, 1};
  BoundaryLoop hole;
  hole.points = {{0.25, third}, {0.75, third}, {0.5, 2 * third}};
  hole.point_ids = {4, 5, 6};
  hole.spacing = {0.05, 0.05, 0.05};
  hole.groups = {2, 2, 2};
  b.loops = {outer, hole};
  BoundarySlit slit;
  slit.points = {{0.1, 0.1}, {0.2, 0.1 + tiny}, {0.3, 0.15}};
  slit.point_ids = {7, 8, 9};
  slit.groups = {-1, 2};
  b.slits = {slit};
  b.fixed_nodes = {{0.9, 0.9}};
  b.fixed_ids = {10};
  b.groups = {{1, "outer"}, {2, "hole wall"}};
  b.area = 1.0 - 0.5 * 0.5 * third;
  return b;
}

RegionMesh sample_region_mesh() {
  RegionMesh m;
  m.region_id = 1;
  m.region_name = "tumour";
  m.material = {2, "tumour tissue"};
  m.nodes = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5 + 1e-17}};
  m.origin = {NodeOrigin::boundary, NodeOrigin::boundary, NodeOrigin::fixed, NodeOrigin::boundary, NodeOrigin::layer};
  m.layer = {0, 0, 0, 0, 1};
  m.boundary_ids = {10, 11, 12, 13, -1};
  m.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  m.boundary_edges = {{0, 1, 1}, {1, 2, 1}, {2, 3, 0}, {3, 0, 1}};
  m.groups = {{1, "skin"}};
  return m;
}

Grid sample_grid() {
  Grid g;
  g.nodes = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {third, 0.1}, {huge, -huge}};
  g.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  g.triangle_material = {1, 1, 7, 7};
  g.triangle_region = {1, 1, 2, 2};
  g.materials = {{1, "fat"}, {7, "muscle"}};
  g.regions = {{1, "left"}, {2, "right"}};
  g.groups = {{1, "skin"}, {4, "bone"}};
  g.boundary_edges = {{0, 1, 1}, {1, 2, 4}, {2, 4, 0}, {2, 3, 1}, {3, 0, 1}};  // every border edge listed
  g.bandwidth_before = 5;
  g.bandwidth_after = 2;
  return g;
}

DensityField sample_density() {
  DensityField d;
  d.nodes = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  d.triangles = {{0, 1, 2}, {0, 2, 3}};
  d.h = {0.1, third, tiny, 1e300};
  return d;
}

DensityField sample_metric_density() {
  DensityField d;
  d.nodes = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  d.triangles = {{0, 1, 2}, {0, 2, 3}};
  const double c = std::cos(0.3), s = std::sin(0.3);
  const double l1 = 1e4, l2 = third;  // spacings 0.01 and sqrt(3)
  d.metric = {isotropic_metric(0.1),
              {1e4, 0, 1},
              metric_from_eigen(l1, l2, c, s),
              {third, -0.0, 1e10}};
  return d;
}

Solution sample_solution() {
  Solution s;
  s.node_count = 3;
  s.grid = "work/grid.json";
  s.solver = "fem2d";
  s.steps = {{0.0, {1.0, third, -0.0}, {{0.1, 0.2}, {-third, tiny}, {0, 0}}},
             {0.5, {2.0, 2 * third, -1e-300}, {{1, 2}, {3, 4}, {5, 6}}}};
  return s;
}

SystemFile sample_system() {
  SystemFile s;
  MaterialProps tissue;
  tissue.id = 1;
  tissue.name = "tissue";
  tissue.c = 3.6e6;
  tissue.k[0] = tissue.k[3] = 0.5;
  tissue.omega = 2000 * third;
  tissue.Ta = 37;
  MaterialProps fibre;
  fibre.id = 4;
  fibre.name = "fibre";
  fibre.c = 1.0;
  fibre.k[0] = 2.0; fibre.k[1] = 0.1; fibre.k[2] = 0.1; fibre.k[3] = third;
  s.materials = {tissue, fibre};
  s.groups = {{1, "skin"}, {2, "core"}, {3, "cut"}};
  BoundaryCondition dirichlet;
  dirichlet.group = 1;
  dirichlet.group_name = "skin";
  dirichlet.type = BcType::dirichlet;
  dirichlet.value = {"37 + sin(x*_pi) * y", false, 0};
  BoundaryCondition neumann;
  neumann.group = 2;
  neumann.group_name = "core";
  neumann.type = BcType::neumann;
  neumann.value = {"0.1", true, 0.1};
  BoundaryCondition robin;
  robin.group = 3;
  robin.group_name = "cut";
  robin.type = BcType::robin;
  robin.h = {"10", true, 10};
  robin.Tamb = {"20 + t", false, 0};
  s.boundary_conditions = {dirichlet, neumann, robin};
  Source area;
  area.type = SourceType::area;
  area.material = "fibre";
  area.strength = {"1e5", true, 1e5};
  area.name = "heating";
  Source disc;
  disc.type = SourceType::disc;
  disc.center = {0.5, third};
  disc.radius = 0.05;
  disc.strength = {"1000 * exp(-t)", false, 0};
  disc.name = "probe";
  Source point;
  point.type = SourceType::point;
  point.center = {0.25, 0.75};
  point.strength = {"3", true, 3};
  s.sources = {area, disc, point};
  s.time.transient = true;
  s.time.theta = 0.5;
  s.time.dt = 0.01;
  s.time.steps = 100;
  s.time.end_time = 1.0;
  s.time.initial = {"37 - x", false, 0};
  s.time.initial_solution = "previous/solution.json";
  s.time.output_every = 10;
  s.physics_resolution = 30;
  s.exact = "x*y + t";
  return s;
}

void write_sample(const std::string& kind, const std::string& path) {
  if (kind == "geometry") write_geometry_file(path, sample_geometry());
  else if (kind == "boundary") write_boundary_file(path, sample_boundary());
  else if (kind == "region-mesh") write_region_mesh_file(path, sample_region_mesh());
  else if (kind == "grid") write_grid_file(path, sample_grid());
  else if (kind == "density") write_density_file(path, sample_density());
  else if (kind == "density-metric") write_density_file(path, sample_metric_density());
  else if (kind == "solution") write_solution_file(path, sample_solution());
  else if (kind == "system") write_system_file(path, sample_system());
  else throw std::logic_error("unknown kind " + kind);
}

void read_with(const std::string& kind, const std::string& path) {
  if (kind == "geometry") read_geometry_file(path);
  else if (kind == "boundary") read_boundary_file(path);
  else if (kind == "region-mesh") read_region_mesh_file(path);
  else if (kind == "grid") read_grid_file(path);
  else if (kind == "density" || kind == "density-metric") read_density_file(path);
  else if (kind == "solution") read_solution_file(path);
  else if (kind == "system") read_system_file(path);
  else throw std::logic_error("unknown kind " + kind);
}

void write_json_text(const std::string& path, const Json& doc) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << doc.dump(1);
  if (!out) throw std::runtime_error("cannot write " + path);
}

Grid perturbed_square_grid(int n) {
  Grid g;
  g.nodes.reserve(std::size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      g.nodes.push_back({(i + 0.1 * std::sin(i * 7.0 + j)) / (n - 1), (j + 0.1 * std::cos(j * 3.0 + i)) / (n - 1)});
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      g.triangles.push_back({a, b, c});
      g.triangles.push_back({a, c, d});
    }
  return g;
}

}  // namespace offsetmesh::test
