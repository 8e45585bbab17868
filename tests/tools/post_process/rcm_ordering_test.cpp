// Reverse Cuthill-McKee: a shuffled numbering of a lattice grid has a bandwidth of the order of
// the node count; RCM brings it down to the order of the lattice width (at least 10x smaller).
#include "tools/post_process/rcm_ordering.hpp"

#include <gtest/gtest.h>

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/cuthill_mckee_ordering.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <set>

#include "tests/tools/post_process/lattice_regions.hpp"
#include "tools/post_process/merge_regions.hpp"

using namespace offsetmesh;

namespace {

Grid shuffled_lattice(int nx, int ny, unsigned seed) {
  Grid grid = post_process::merge_region_meshes({test::lattice_region(1, 0, nx, ny, 1.0 / nx, nx + 1, false, false)}, {});
  std::vector<int> perm(grid.nodes.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(perm.begin(), perm.end(), rng);
  post_process::renumber_nodes(grid, perm);
  return grid;
}

double area_of(const Grid& g) {
  double a = 0;
  for (const auto& t : g.triangles) a += orient2d(g.nodes[t[0]], g.nodes[t[1]], g.nodes[t[2]]) / 2;
  return a;
}

}  // namespace

TEST(RcmOrdering, ShuffledLatticeBandwidthDropsAtLeastTenfold) {
  Grid grid = shuffled_lattice(60, 40, 12345);
  const double area = area_of(grid);
  const auto edges_before = grid.boundary_edges.size();
  post_process::reduce_bandwidth(grid);
  EXPECT_GT(grid.bandwidth_before, 1000);
  EXPECT_LE(grid.bandwidth_after * 10, grid.bandwidth_before)
      << "before " << grid.bandwidth_before << " after " << grid.bandwidth_after;
  // A lattice 41 nodes high ordered level by level has a bandwidth near its width.
  EXPECT_LE(grid.bandwidth_after, 2 * 41 + 2);
  EXPECT_EQ(grid.bandwidth_after, post_process::mesh_bandwidth(grid.triangles));
  // Same mesh: area, orientation and boundary preserved.
  EXPECT_NEAR(area_of(grid), area, 1e-12);
  for (const auto& t : grid.triangles) EXPECT_GT(orient2d(grid.nodes[t[0]], grid.nodes[t[1]], grid.nodes[t[2]]), 0);
  EXPECT_EQ(grid.boundary_edges.size(), edges_before);
}

TEST(RcmOrdering, OrderingIsAPermutationEvenWithSeveralComponents) {
  // Two disjoint lattices (no shared ids): two components.
  Grid grid = post_process::merge_region_meshes(
      {test::lattice_region(1, 0, 5, 5, 0.2, 100, false, false), test::lattice_region(2, 10, 15, 5, 0.2, 100, false, false)}, {});
  const auto order = post_process::rcm_ordering(grid.nodes.size(), grid.triangles);
  std::set<int> values(order.begin(), order.end());
  ASSERT_EQ(values.size(), grid.nodes.size());
  EXPECT_EQ(*values.begin(), 0);
  EXPECT_EQ(*values.rbegin(), int(grid.nodes.size()) - 1);
}

namespace {

// Boost's whole cuthill_mckee_ordering(graph, permutation, colour, degree) on the node graph, as
// rcm_ordering called it before it searched the components itself: the reference numbering.
std::vector<int> boost_rcm(std::size_t node_count, const std::vector<Triangle>& triangles) {
  using Graph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, boost::no_property, boost::no_property,
                                                   std::uint32_t, std::size_t>;
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      edges.insert({std::uint32_t(t[k]), std::uint32_t(t[(k + 1) % 3])});
      edges.insert({std::uint32_t(t[(k + 1) % 3]), std::uint32_t(t[k])});
    }
  const Graph graph(boost::edges_are_sorted, edges.begin(), edges.end(), Graph::vertices_size_type(node_count),
                    Graph::edges_size_type(edges.size()));
  std::vector<boost::default_color_type> colour(node_count);
  std::vector<std::uint32_t> old_of_new(node_count);
  boost::cuthill_mckee_ordering(graph, old_of_new.rbegin(),
                                boost::make_iterator_property_map(colour.begin(), boost::get(boost::vertex_index, graph)),
                                boost::make_out_degree_map(graph));
  std::vector<int> new_index(node_count, -1);
  for (std::size_t k = 0; k < node_count; ++k) new_index[old_of_new[k]] = int(k);
  return new_index;
}

}  // namespace

// The numbering is Boost's own, node for node (the grid's bytes depend on it): on a shuffled
// lattice, and on three components given in shuffled order with two nodes in no triangle.
TEST(RcmOrdering, NumberingIsBoostsCuthillMcKeeNodeForNode) {
  const Grid lattice = shuffled_lattice(37, 23, 99);
  EXPECT_EQ(post_process::rcm_ordering(lattice.nodes.size(), lattice.triangles), boost_rcm(lattice.nodes.size(), lattice.triangles));

  Grid parts = post_process::merge_region_meshes({test::lattice_region(1, 0, 7, 4, 0.2, 100, false, false),
                                                  test::lattice_region(2, 10, 12, 9, 0.2, 100, false, false),
                                                  test::lattice_region(3, 30, 33, 3, 0.2, 100, false, false)},
                                                 {});
  std::vector<int> perm(parts.nodes.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937 rng(7);
  std::shuffle(perm.begin(), perm.end(), rng);
  post_process::renumber_nodes(parts, perm);
  const std::size_t with_isolated = parts.nodes.size() + 2;
  EXPECT_EQ(post_process::rcm_ordering(with_isolated, parts.triangles), boost_rcm(with_isolated, parts.triangles));
}

// Ties in every form: wheels whose hubs have more neighbours than std::sort sorts by insertion
// (16: beyond it the order among equal degrees is introsort's), each inside a ring of quads split
// by a random diagonal (rim degrees 4 to 6), numbered at random. The numbering is still Boost's,
// node for node.
TEST(RcmOrdering, NumberingIsBoostsOnWheelsWithManyTiedNeighbours) {
  std::mt19937 rng(2024);
  for (const int spokes : {5, 17, 40, 97}) {
    // node 0 the hub, 1..spokes the inner rim, spokes+1..2*spokes the outer rim
    std::vector<Triangle> triangles;
    for (int i = 0; i < spokes; ++i) {
      const int a = 1 + i, b = 1 + (i + 1) % spokes, c = a + spokes, d = b + spokes;
      triangles.push_back({0, a, b});
      if (rng() % 2) triangles.push_back({a, c, d}), triangles.push_back({a, d, b});
      else triangles.push_back({a, c, b}), triangles.push_back({b, c, d});
    }
    const std::size_t nodes = std::size_t(2 * spokes + 1);
    std::vector<int> perm(nodes);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    for (auto& t : triangles)
      for (int& v : t) v = perm[std::size_t(v)];
    EXPECT_EQ(post_process::rcm_ordering(nodes, triangles), boost_rcm(nodes, triangles)) << spokes << " spokes";
  }
}
