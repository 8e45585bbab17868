// The solution file (fem2d -> assess): nodal temperatures per time step, with nodal gradients
// recovered by area-weighted averaging. Spec: formats/solution.md.
#pragma once

#include <string>
#include <vector>

#include "formats/common_types.hpp"
#include "formats/encoding.hpp"

namespace offsetmesh {

struct SolutionStep {
  double time = 0;                 // 0 for a steady solve
  std::vector<double> T;           // per grid node
  std::vector<Vec2> grad;          // per grid node: recovered grad T
};

struct Solution {
  std::size_t node_count = 0;      // must equal the grid's node count
  std::string grid;                // the grid file it was solved on (informative)
  std::string solver;              // "fem2d", "freefem", ...
  std::vector<SolutionStep> steps; // at least one; steady: exactly one
};

Solution read_solution_file(const std::string& path);
// Encoding: text, binary (raw-le blocks) or automatic by size; the default follows
// OFFSETMESH_ENCODING (formats/encoding.hpp). Readers accept either.
void write_solution_file(const std::string& path, const Solution& solution, Encoding encoding = Encoding::from_environment);

}  // namespace offsetmesh
