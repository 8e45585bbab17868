// VTK output of a solution for ParaView: solution.vtu (temperature and recovered gradient as point
// data, material id as cell data) and, for transient runs, one .vtu per kept step with a .pvd
// collection. fem2d's own small ASCII writer (post_process's vtu_export was not available).
#pragma once

#include <string>

#include "formats/grid_file.hpp"
#include "formats/solution_file.hpp"

namespace offsetmesh::fem2d {

void write_solution_vtu(const std::string& path, const Grid& grid, const SolutionStep& step);

// Writes <stem>-NNNN.vtu for every step and <stem>.pvd next to `vtu_path`, and the last step as vtu_path.
void write_solution_vtu_series(const std::string& vtu_path, const Grid& grid, const Solution& solution);

}  // namespace offsetmesh::fem2d
