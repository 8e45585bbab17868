// Write -> read -> compare every field of every stage file, doubles bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "tests/formats/format_samples.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::test {
namespace {

// Bitwise equality: -0.0 differs from 0.0, and every last bit of 1/3 must survive.
::testing::AssertionResult same_double(double a, double b) {
  if (std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << std::hexfloat << a << " != " << b;
}

void expect_same(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(same_double(a[i].x, b[i].x)) << "point " << i;
    EXPECT_TRUE(same_double(a[i].y, b[i].y)) << "point " << i;
  }
}

void expect_same(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_double(a[i], b[i])) << "value " << i;
}

void expect_same(const std::vector<BoundaryGroup>& a, const std::vector<BoundaryGroup>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].name, b[i].name);
  }
}

void expect_same(const std::vector<MaterialRef>& a, const std::vector<MaterialRef>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].name, b[i].name);
  }
}

void expect_same(const std::vector<GroupedEdge>& a, const std::vector<GroupedEdge>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].a, b[i].a);
    EXPECT_EQ(a[i].b, b[i].b);
    EXPECT_EQ(a[i].group, b[i].group);
  }
}

void expect_same(const ScalarExpr& a, const ScalarExpr& b) {
  EXPECT_EQ(a.is_constant, b.is_constant);
  if (a.is_constant) {
    EXPECT_TRUE(same_double(a.constant, b.constant));
  } else {
    EXPECT_EQ(a.expr, b.expr);
  }
}

std::string scratch_file(const std::string& name) { return scratch_dir("formats_round_trip_" + name) + "/" + name; }

TEST(FormatRoundTrip, Geometry) {
  const GeometryFile a = sample_geometry();
  const std::string path = scratch_file("geometry.json");
  write_geometry_file(path, a);
  const GeometryFile b = read_geometry_file(path);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.units, b.units);
  EXPECT_EQ(a.boundary_resolution, b.boundary_resolution);
  EXPECT_EQ(a.physics_resolution, b.physics_resolution);
  EXPECT_TRUE(same_double(a.h0, b.h0));
  expect_same(a.points, b.points);
  expect_same(a.spacing, b.spacing);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    EXPECT_EQ(a.segments[i].a, b.segments[i].a);
    EXPECT_EQ(a.segments[i].b, b.segments[i].b);
    EXPECT_EQ(a.segments[i].group, b.segments[i].group);
    EXPECT_EQ(a.segments[i].entity, b.segments[i].entity);
  }
  EXPECT_EQ(a.entities, b.entities);
  expect_same(a.groups, b.groups);
  ASSERT_EQ(a.regions.size(), b.regions.size());
  for (std::size_t i = 0; i < a.regions.size(); ++i) {
    EXPECT_EQ(a.regions[i].name, b.regions[i].name);
    EXPECT_EQ(a.regions[i].material, b.regions[i].material);
    ASSERT_EQ(a.regions[i].seed.has_value(), b.regions[i].seed.has_value());
    if (a.regions[i].seed) {
      expect_same({*a.regions[i].seed}, {*b.regions[i].seed});
    }
    EXPECT_EQ(a.regions[i].loop_entity, b.regions[i].loop_entity);
    ASSERT_EQ(a.regions[i].max_size.has_value(), b.regions[i].max_size.has_value());
    if (a.regions[i].max_size) {
      EXPECT_TRUE(same_double(*a.regions[i].max_size, *b.regions[i].max_size));
    }
  }
  EXPECT_EQ(a.default_material, b.default_material);
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].id, b.materials[i].id);
    EXPECT_EQ(a.materials[i].name, b.materials[i].name);
  }
  expect_same(a.holes, b.holes);
  EXPECT_EQ(a.fixed_points, b.fixed_points);
  EXPECT_EQ(a.convex_hull, b.convex_hull);
}

TEST(FormatRoundTrip, Boundary) {
  const BoundaryFile a = sample_boundary();
  const std::string path = scratch_file("region-2.boundary.json");
  write_boundary_file(path, a);
  const BoundaryFile b = read_boundary_file(path);
  EXPECT_EQ(a.region_id, b.region_id);
  EXPECT_EQ(a.region_name, b.region_name);
  EXPECT_EQ(a.material.id, b.material.id);
  EXPECT_EQ(a.material.name, b.material.name);
  EXPECT_TRUE(same_double(a.h0, b.h0));
  ASSERT_TRUE(b.max_size.has_value());
  EXPECT_TRUE(same_double(*a.max_size, *b.max_size));
  EXPECT_TRUE(same_double(a.area, b.area));
  ASSERT_EQ(a.loops.size(), b.loops.size());
  for (std::size_t l = 0; l < a.loops.size(); ++l) {
    EXPECT_EQ(a.loops[l].outer, b.loops[l].outer);
    expect_same(a.loops[l].points, b.loops[l].points);
    EXPECT_EQ(a.loops[l].point_ids, b.loops[l].point_ids);
    expect_same(a.loops[l].spacing, b.loops[l].spacing);
    EXPECT_EQ(a.loops[l].groups, b.loops[l].groups);
  }
  ASSERT_EQ(a.slits.size(), b.slits.size());
  for (std::size_t s = 0; s < a.slits.size(); ++s) {
    expect_same(a.slits[s].points, b.slits[s].points);
    EXPECT_EQ(a.slits[s].point_ids, b.slits[s].point_ids);
    EXPECT_EQ(a.slits[s].groups, b.slits[s].groups);
  }
  expect_same(a.fixed_nodes, b.fixed_nodes);
  EXPECT_EQ(a.fixed_ids, b.fixed_ids);
  expect_same(a.groups, b.groups);
}

TEST(FormatRoundTrip, BoundaryWithoutOptionalFields) {
  BoundaryFile a = sample_boundary();
  a.max_size.reset();
  a.slits.clear();
  a.fixed_nodes.clear();
  a.fixed_ids.clear();
  for (auto& loop : a.loops) loop.point_ids.clear();  // unknown geometry ids are allowed
  const std::string path = scratch_file("bare.boundary.json");
  write_boundary_file(path, a);
  const BoundaryFile b = read_boundary_file(path);
  EXPECT_FALSE(b.max_size.has_value());
  EXPECT_TRUE(b.slits.empty());
  EXPECT_TRUE(b.fixed_nodes.empty());
  EXPECT_TRUE(b.loops[0].point_ids.empty());
}

TEST(FormatRoundTrip, RegionMesh) {
  const RegionMesh a = sample_region_mesh();
  const std::string path = scratch_file("region-1.mesh.json");
  write_region_mesh_file(path, a);
  const RegionMesh b = read_region_mesh_file(path);
  EXPECT_EQ(a.region_id, b.region_id);
  EXPECT_EQ(a.region_name, b.region_name);
  EXPECT_EQ(a.material.id, b.material.id);
  EXPECT_EQ(a.material.name, b.material.name);
  expect_same(a.nodes, b.nodes);
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_EQ(a.layer, b.layer);
  EXPECT_EQ(a.boundary_ids, b.boundary_ids);
  EXPECT_EQ(a.triangles, b.triangles);
  expect_same(a.boundary_edges, b.boundary_edges);
  expect_same(a.groups, b.groups);
}

TEST(FormatRoundTrip, Grid) {
  const Grid a = sample_grid();
  const std::string path = scratch_file("grid.json");
  write_grid_file(path, a);
  const Grid b = read_grid_file(path);
  expect_same(a.nodes, b.nodes);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_material, b.triangle_material);
  EXPECT_EQ(a.triangle_region, b.triangle_region);
  expect_same(a.materials, b.materials);
  expect_same(a.regions, b.regions);
  expect_same(a.groups, b.groups);
  expect_same(a.boundary_edges, b.boundary_edges);
  EXPECT_EQ(a.bandwidth_before, b.bandwidth_before);
  EXPECT_EQ(a.bandwidth_after, b.bandwidth_after);
}

TEST(FormatRoundTrip, Density) {
  const DensityField a = sample_density();
  const std::string path = scratch_file("density.json");
  write_density_file(path, a);
  const DensityField b = read_density_file(path);
  expect_same(a.nodes, b.nodes);
  EXPECT_EQ(a.triangles, b.triangles);
  expect_same(a.h, b.h);
}

TEST(FormatRoundTrip, MetricDensity) {
  // The tensor form comes back exactly, in both encodings, and the reader's scalar view h is each
  // metric's shortest spacing (what an isotropic reader meets).
  const DensityField a = sample_metric_density();
  for (const Encoding e : {Encoding::text, Encoding::binary}) {
    const std::string path = scratch_file("metric-density.json");
    write_density_file(path, a, e);
    const DensityField b = read_density_file(path);
    expect_same(a.nodes, b.nodes);
    EXPECT_EQ(a.triangles, b.triangles);
    ASSERT_EQ(a.metric.size(), b.metric.size());
    for (std::size_t i = 0; i < a.metric.size(); ++i) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.metric[i].m11), std::bit_cast<std::uint64_t>(b.metric[i].m11)) << i;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.metric[i].m12), std::bit_cast<std::uint64_t>(b.metric[i].m12)) << i;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.metric[i].m22), std::bit_cast<std::uint64_t>(b.metric[i].m22)) << i;
    }
    ASSERT_EQ(b.h.size(), 4u);
    EXPECT_DOUBLE_EQ(b.h[0], 0.1);
    EXPECT_DOUBLE_EQ(b.h[1], 0.01);
    EXPECT_NEAR(b.h[2], 0.01, 1e-15);
    EXPECT_DOUBLE_EQ(b.h[3], 1e-5);
    EXPECT_FALSE(read_json_file(path).contains("h")) << "the writer writes the metric alone";
  }
  // A scalar file reads as a scalar density.
  const std::string scalar = scratch_file("scalar-density.json");
  write_density_file(scalar, sample_density());
  EXPECT_FALSE(read_density_file(scalar).anisotropic());
}

TEST(FormatRoundTrip, Solution) {
  const Solution a = sample_solution();
  const std::string path = scratch_file("solution.json");
  write_solution_file(path, a);
  const Solution b = read_solution_file(path);
  EXPECT_EQ(a.node_count, b.node_count);
  EXPECT_EQ(a.grid, b.grid);
  EXPECT_EQ(a.solver, b.solver);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_TRUE(same_double(a.steps[k].time, b.steps[k].time));
    expect_same(a.steps[k].T, b.steps[k].T);
    expect_same(a.steps[k].grad, b.steps[k].grad);
  }
}

TEST(FormatRoundTrip, System) {
  const SystemFile a = sample_system();
  const std::string path = scratch_file("system.json");
  write_system_file(path, a);
  const SystemFile b = read_system_file(path);
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    const MaterialProps &x = a.materials[i], &y = b.materials[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.name, y.name);
    EXPECT_TRUE(same_double(x.c, y.c));
    for (int j = 0; j < 4; ++j) EXPECT_TRUE(same_double(x.k[j], y.k[j])) << "material " << i << " k[" << j << "]";
    EXPECT_TRUE(same_double(x.omega, y.omega));
    EXPECT_TRUE(same_double(x.Ta, y.Ta));
  }
  expect_same(a.groups, b.groups);
  ASSERT_EQ(a.boundary_conditions.size(), b.boundary_conditions.size());
  for (std::size_t i = 0; i < a.boundary_conditions.size(); ++i) {
    const BoundaryCondition &x = a.boundary_conditions[i], &y = b.boundary_conditions[i];
    EXPECT_EQ(x.group, y.group);
    EXPECT_EQ(x.group_name, y.group_name);
    EXPECT_EQ(x.type, y.type);
    if (x.type == BcType::robin) {
      expect_same(x.h, y.h);
      expect_same(x.Tamb, y.Tamb);
    } else {
      expect_same(x.value, y.value);
    }
  }
  ASSERT_EQ(a.sources.size(), b.sources.size());
  for (std::size_t i = 0; i < a.sources.size(); ++i) {
    const Source &x = a.sources[i], &y = b.sources[i];
    EXPECT_EQ(x.type, y.type);
    EXPECT_EQ(x.material, y.material);
    EXPECT_EQ(x.name, y.name);
    expect_same(x.strength, y.strength);
    expect_same({x.center}, {y.center});
    EXPECT_TRUE(same_double(x.radius, y.radius));
  }
  EXPECT_EQ(a.time.transient, b.time.transient);
  EXPECT_TRUE(same_double(a.time.theta, b.time.theta));
  EXPECT_EQ(a.time.dt, b.time.dt);
  EXPECT_EQ(a.time.fourier, b.time.fourier);
  EXPECT_EQ(a.time.steps, b.time.steps);
  EXPECT_EQ(a.time.end_time, b.time.end_time);
  expect_same(a.time.initial, b.time.initial);
  EXPECT_EQ(a.time.initial_solution, b.time.initial_solution);
  EXPECT_EQ(a.time.output_every, b.time.output_every);
  EXPECT_EQ(a.physics_resolution, b.physics_resolution);
  EXPECT_EQ(a.exact, b.exact);
}

TEST(FormatRoundTrip, SystemTimeIsSpelledAsInTheProblem) {
  // The time settings carry "mode" as the problem file does, and a Fourier number in place of dt.
  SystemFile a = sample_system();
  a.time.dt.reset();
  a.time.fourier = 0.4;
  const std::string path = scratch_file("system-fourier.json");
  write_system_file(path, a);
  const Json doc = read_json_file(path);
  EXPECT_EQ(doc["time"]["mode"], "transient");
  EXPECT_FALSE(doc["time"].contains("transient"));
  const SystemFile b = read_system_file(path);
  EXPECT_TRUE(b.time.transient);
  EXPECT_FALSE(b.time.dt);
  EXPECT_EQ(b.time.fourier, 0.4);
  // Both a time step and a Fourier number: refused by the writer, as the problem reader refuses them.
  a.time.dt = 0.01;
  try {
    write_system_file(path, a);
    ADD_FAILURE() << "a time step and a Fourier number were written";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exactly one of \"dt\" and \"fourier\""), std::string::npos) << e.what();
  }
}

TEST(FormatReading, SystemPhysicsReadsTheProblemSpellings) {
  // A Neumann condition's "q" (a Dirichlet one's "T") and a point source's "at", as a user writes them in the
  // problem file, read the same in the system file.
  const std::string path = scratch_file("system-dialect.json");
  write_system_file(path, sample_system());
  Json doc = read_json_file(path);
  Json& bc = doc["boundary_conditions"][1];
  ASSERT_EQ(bc["type"], "neumann");
  bc["q"] = 0.25;
  bc.erase("value");
  Json& point = doc["sources"][2];
  ASSERT_EQ(point["type"], "point");
  point["at"] = Json::array({0.25, 0.5});
  point.erase("center");
  {
    std::ofstream out(path);
    out << doc.dump();
  }
  const SystemFile b = read_system_file(path);
  EXPECT_EQ(b.boundary_conditions[1].value.constant, 0.25);
  EXPECT_EQ(b.sources[2].center.x, 0.25);
  EXPECT_EQ(b.sources[2].center.y, 0.5);
}

TEST(FormatRoundTrip, ScalarExprKeepsItsJsonType) {
  // A number stays a number (constant) and a string stays an expression, even "5".
  const std::string path = scratch_file("system-expr.json");
  SystemFile s = sample_system();
  s.boundary_conditions[0].value = {"5", false, 0};
  write_system_file(path, s);
  const Json doc = read_json_file(path);
  EXPECT_TRUE(doc["boundary_conditions"][0]["value"].is_string());
  EXPECT_TRUE(doc["boundary_conditions"][1]["value"].is_number());
  const SystemFile b = read_system_file(path);
  EXPECT_FALSE(b.boundary_conditions[0].value.is_constant);
  EXPECT_EQ(b.boundary_conditions[0].value.expr, "5");
  EXPECT_TRUE(b.boundary_conditions[1].value.is_constant);
  EXPECT_EQ(b.boundary_conditions[1].value.constant, 0.1);
  EXPECT_EQ(b.boundary_conditions[1].value.expr, "0.1");
  // A scalar conductivity is written as a number, an anisotropic one as a 2x2 array.
  EXPECT_TRUE(doc["materials"][0]["k"].is_number());
  EXPECT_TRUE(doc["materials"][1]["k"].is_array());
}

TEST(FormatRoundTrip, EveryFileCarriesItsHeader) {
  for (const std::string kind : all_kinds) {
    const std::string path = scratch_file("header-" + kind + ".json");
    write_sample(kind, path);
    const Json doc = read_json_file(path);
    EXPECT_EQ(doc.at("format"), "offsetmesh-" + kind);
    EXPECT_EQ(doc.at("version"), 1);
  }
}

}  // namespace
}  // namespace offsetmesh::test

namespace offsetmesh::test {
namespace {

TEST(FormatReading, HandWrittenTextWithEscapesExponentsAndOddSpacing) {
  // The fast reader and the plain one must agree on every valid spelling of the same values.
  const std::string path = scratch_dir("formats_read_spellings") + "/grid.json";
  write_file_atomic(path, std::string(R"({ "version" : 1 , "format":"offsetmesh-grid",
    "materials":[{"id":1,"name":"f\u00e4t \"x\"\n"}], "regions":[{"id":1,"name":"r\u00e9gion"}],"groups":[ ],
    "nodes":[ [0,0] , [1E0,0.0],[ 1 , 1e-0 ],[-0.0,1],	[0.1e1,2.5E+0]],
    "triangles":[[0,1,2],[0,2,3],[ 2 ,4, 3]],"triangle_material":[1,1,1],"triangle_region":[1,1,1],
    "boundary_edges":[[0,1,0],[1,2,0],[2,4,0],[4,3,0],[3,0,0]],"bandwidth_before":3, "ignored_future_key": {"a": [1, 2, null]}})"));
  const Grid g = read_grid_file(path);
  ASSERT_EQ(g.nodes.size(), 5u);
  EXPECT_EQ(g.materials[0].name, "f\xc3\xa4t \"x\"\n");
  EXPECT_EQ(g.regions[0].name, "r\xc3\xa9gion");
  EXPECT_EQ(g.nodes[1].x, 1.0);
  EXPECT_EQ(g.nodes[2].y, 1.0);
  EXPECT_TRUE(std::signbit(g.nodes[3].x));
  EXPECT_EQ(g.nodes[4].x, 1.0);
  EXPECT_EQ(g.nodes[4].y, 2.5);
  EXPECT_EQ(g.triangles[2], (Triangle{2, 4, 3}));
  EXPECT_EQ(g.bandwidth_before, 3);
}

TEST(FormatReading, InvalidJsonIsRejectedLikeThePlainParser) {
  // Trailing commas, leading zeros, NaN literals: not JSON, whatever a fast path might accept.
  const std::string dir = scratch_dir("formats_read_invalid");
  const std::string head = R"({"format":"offsetmesh-density","version":1,"triangles":[[0,1,2]],"h":[1,1,1],"nodes":)";
  for (const std::string nodes : {"[[0,0],[1,0],[0,1],]", "[[0,0],[01,0],[0,1]]", "[[0,0],[1,0],[0,NaN]]",
                                  "[[0,0],[1,0],[0,.5]]", "[[0,0],[1,0],[0,1e]]", "[[0,0],[1,0],[0,+1]]"}) {
    const std::string path = dir + "/density.json";
    write_file_atomic(path, head + nodes + "}");
    EXPECT_THROW(read_density_file(path), InputError) << nodes;
  }
}

}  // namespace
}  // namespace offsetmesh::test
