// The heat conduction problem fem2d solves, checked and compiled from a Grid and a SystemFile:
//   c dT/dt = div(k grad T) - omega (T - Ta) + S        on linear triangles, per material,
// with Dirichlet T = T0, Neumann q.n = q0, Robin q.n = h (T - Tamb) per boundary group
// (q = -k grad T, n the outward normal, q0 > 0: heat leaves). Materials meet with continuous T.
#pragma once

#include <array>

#include <string>
#include <vector>

#include "formats/grid_file.hpp"
#include "formats/system_file.hpp"
#include "libcommon/expression.hpp"

namespace offsetmesh::fem2d {

struct MaterialModel {
  int id = 0;
  std::string name;
  double c = 1;              // volumetric heat capacity, > 0
  double k[4] = {1, 0, 0, 1};// conductivity tensor, row-major, symmetric positive definite
  double omega = 0;          // perfusion, >= 0
  double Ta = 0;
};

struct BoundaryModel {
  int group = 0;
  std::string name;
  BcType type = BcType::dirichlet;
  Expression value;          // dirichlet T0, neumann q0
  Expression h, Tamb;        // robin
  std::vector<int> edges;    // indices into Grid::boundary_edges
};

struct SourceModel {
  SourceType type = SourceType::area;
  std::string name;
  int material_index = -1;   // area: index into HeatModel::materials, -1: everywhere
  Expression strength;       // area/disc: per unit area; point: total
  Vec2 center;
  double radius = 0;
  // point: the grid triangle holding the centre and the centre's barycentric weights in it
  // (libcommon/size_field.hpp's locator); -1 when the centre lies outside the grid.
  int point_triangle = -1;
  std::array<double, 3> point_weight{0, 0, 0};
};

struct HeatModel {
  const Grid* grid = nullptr;
  std::vector<MaterialModel> materials;
  std::vector<int> triangle_material;     // per triangle: index into materials
  std::vector<double> triangle_area;      // per triangle, > 0
  std::vector<BoundaryModel> boundaries;  // one per boundary group present on the grid
  std::vector<SourceModel> sources;
  double source_scale = 1;
  bool has_dirichlet = false;
  bool time_dependent_operator = false;   // a Robin h depends on t
};

// A system file value as an expression: a constant (finite, else InputError naming `where`) or
// the compiled expression.
Expression field_expression(const ScalarExpr& value, const std::string& where);

struct ModelOptions {
  std::string grid_path = "grid";      // for messages
  std::string system_path = "system";
  double source_scale = 1;
  bool steady = true;                  // the steady problem must be well posed
};

// Checks the grid (finite coordinates, valid indices, counter-clockwise non-degenerate triangles)
// and the system (every material used has properties, k symmetric positive definite, c > 0,
// omega >= 0, every boundary group on the grid has a condition) and compiles the expressions.
// Throws InputError naming the file and the entity. `grid` must outlive the model.
HeatModel build_heat_model(const Grid& grid, const SystemFile& system, const ModelOptions& options);

}  // namespace offsetmesh::fem2d
