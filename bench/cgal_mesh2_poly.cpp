// CGAL 5.5 Mesh_2 (Delaunay refinement) on a Triangle .poly domain, for bench/compare_meshers.py.
// Usage: cgal_mesh2_poly IN.poly EDGE_BOUND OUT  -> OUT.node, OUT.ele (Triangle formats, 1-based)
// Shape bound 0.125 (min angle about 20.7 deg, CGAL's guaranteed bound), edge-length bound
// EDGE_BOUND (uniform: Mesh_2's size criterion has no size field). Holes: the .poly's hole points
// seed the "outside" faces. Prints "cgal_mesh_cpu_s S triangles N" on stderr (meshing only, no I/O).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <ctime>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <list>
#include <map>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: cgal_mesh2_poly IN.poly EDGE_BOUND OUT\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  std::size_t nv = 0, dim = 0, na = 0, nb = 0;
  if (!(in >> nv >> dim >> na >> nb)) {
    std::cerr << argv[1] << ": not a .poly file\n";
    return 1;
  }
  std::vector<K::Point_2> points(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    std::size_t id;
    double x, y, skip;
    in >> id >> x >> y;
    for (std::size_t k = 0; k < na + nb; ++k) in >> skip;
    points[id - 1] = K::Point_2(x, y);
  }
  std::size_t ns = 0, sb = 0;
  in >> ns >> sb;
  std::vector<std::pair<std::size_t, std::size_t>> segments(ns);
  for (auto& s : segments) {
    std::size_t id, a, b, m;
    in >> id >> a >> b;
    for (std::size_t k = 0; k < sb; ++k) in >> m;
    s = {a - 1, b - 1};
  }
  std::size_t nh = 0;
  in >> nh;
  std::list<K::Point_2> seeds;
  for (std::size_t i = 0; i < nh; ++i) {
    std::size_t id;
    double x, y;
    in >> id >> x >> y;
    seeds.emplace_back(x, y);
  }
  if (!in) {
    std::cerr << argv[1] << ": truncated\n";
    return 1;
  }
  const double edge_bound = std::stod(argv[2]);

  const std::clock_t start = std::clock();
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> v;
  v.reserve(points.size());
  for (const auto& p : points) v.push_back(cdt.insert(p));
  for (const auto& [a, b] : segments) cdt.insert_constraint(v[a], v[b]);
  CGAL::refine_Delaunay_mesh_2(cdt, seeds.begin(), seeds.end(), Criteria(0.125, edge_bound));
  const double cpu = double(std::clock() - start) / CLOCKS_PER_SEC;

  const std::string out = argv[3];
  std::ofstream node(out + ".node"), ele(out + ".ele");
  std::map<Cdt::Vertex_handle, std::size_t> index;
  node << cdt.number_of_vertices() << " 2 0 0\n";
  node.precision(17);
  for (auto vh : cdt.finite_vertex_handles()) {
    index[vh] = index.size() + 1;
    node << index[vh] << ' ' << vh->point().x() << ' ' << vh->point().y() << '\n';
  }
  std::size_t nt = 0;
  for (auto f : cdt.finite_face_handles()) nt += f->is_in_domain();
  ele << nt << " 3 0\n";
  std::size_t k = 0;
  for (auto f : cdt.finite_face_handles())
    if (f->is_in_domain()) ele << ++k << ' ' << index[f->vertex(0)] << ' ' << index[f->vertex(1)] << ' ' << index[f->vertex(2)] << '\n';
  std::fprintf(stderr, "cgal_mesh_cpu_s %.3f triangles %zu\n", cpu, nt);
  return 0;
}
