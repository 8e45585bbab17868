// VTK output of a solution for ParaView: solution.vtu (temperature and recovered gradient as point
// data, material and region ids as cell data) and, for transient runs, one .vtu per kept step with
// a .pvd collection. Written by the shared writer formats/vtu_writer.hpp (ASCII for small meshes,
// appended raw binary for large ones, by Encoding / OFFSETMESH_ENCODING).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "formats/encoding.hpp"
#include "formats/grid_file.hpp"
#include "formats/solution_file.hpp"

namespace offsetmesh::fem2d {

void write_solution_vtu(const std::string& path, const Grid& grid, const SolutionStep& step,
                        Encoding encoding = Encoding::from_environment);

// Writes <stem>-NNNN.vtu for every step and <stem>.pvd next to `vtu_path`, and the last step as vtu_path.
void write_solution_vtu_series(const std::string& vtu_path, const Grid& grid, const Solution& solution,
                               Encoding encoding = Encoding::from_environment);

// The files write_solution_vtu_series writes for `steps` kept steps: <stem>-NNNN.vtu, <stem>.pvd and
// vtu_path (the members of fem2d's output set).
std::vector<std::string> solution_vtu_series_paths(const std::string& vtu_path, std::size_t steps);

}  // namespace offsetmesh::fem2d
