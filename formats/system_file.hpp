// The system definition file (data_input -> fem2d, assess): materials and their properties,
// boundary conditions per boundary group, sources, time settings, physics resolution.
// Spec: formats/system.md. Values written as strings are muparser expressions of x, y, t.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formats/common_types.hpp"

namespace offsetmesh {

// A constant or a muparser expression of x, y, t (and nothing else).
struct ScalarExpr {
  std::string expr = "0";   // always set; a constant is written as its decimal text
  bool is_constant = true;
  double constant = 0;
};

struct MaterialProps {
  int id = 0;
  std::string name;
  double c = 1.0;             // volumetric heat capacity
  double k[4] = {1, 0, 0, 1}; // conductivity tensor, row-major 2x2; scalar k gives k*I
  double omega = 0.0;         // perfusion coefficient (Pennes), >= 0
  double Ta = 0.0;            // reference (arterial) temperature
};

enum class BcType { dirichlet, neumann, robin };

struct BoundaryCondition {
  int group = 0;              // boundary group id
  std::string group_name;
  BcType type = BcType::dirichlet;
  ScalarExpr value;           // dirichlet: T0; neumann: q0 (q.n, > 0 leaves)
  ScalarExpr h;               // robin: q.n = h (T - Tamb)
  ScalarExpr Tamb;
};

enum class SourceType { area, disc, point };

struct Source {
  SourceType type = SourceType::area;
  std::string material;       // area: the material it covers ("" with an expression: everywhere)
  ScalarExpr strength;        // area/disc: per unit area; point: total
  Vec2 center;                // disc, point
  double radius = 0;          // disc
  std::string name;
};

struct TimeSettings {
  bool transient = false;
  double theta = 1.0;                 // 0 explicit, 0.5 Crank-Nicolson, 1 implicit Euler
  std::optional<double> dt;
  std::optional<double> fourier;      // Fo = k dt / (c h^2), alternative to dt
  std::optional<int> steps;
  std::optional<double> end_time;
  ScalarExpr initial;                 // initial field (constant or expression)
  std::string initial_solution;       // path of a previous solution file, overrides `initial`
  int output_every = 1;
};

struct SystemFile {
  std::vector<MaterialProps> materials;
  std::vector<BoundaryGroup> groups;
  std::vector<BoundaryCondition> boundary_conditions;
  std::vector<Source> sources;
  TimeSettings time;
  int physics_resolution = 0;         // 0: no physics (geometry-only meshing)
  std::optional<std::string> exact;   // exact solution expression, when the problem has one
};

SystemFile read_system_file(const std::string& path);
void write_system_file(const std::string& path, const SystemFile& system);

// A boundary condition's type as the system file writes it ("dirichlet", "neumann", "robin").
const char* bc_type_name(BcType t);

}  // namespace offsetmesh
