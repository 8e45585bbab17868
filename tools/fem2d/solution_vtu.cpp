#include "tools/fem2d/solution_vtu.hpp"

#include <cstdio>
#include <filesystem>
#include <ostream>

#include "formats/vtu_writer.hpp"
#include "libcommon/atomic_file.hpp"

namespace offsetmesh::fem2d {

void write_solution_vtu(const std::string& path, const Grid& grid, const SolutionStep& step, Encoding encoding) {
  VtuContent content;
  content.point_scalars = "temperature";
  content.point_vectors = "gradient";
  content.point_data.push_back({"temperature", 1, step.T});
  VtuArray gradient{"gradient", 3, std::vector<double>(3 * step.grad.size(), 0.0)};
  for (std::size_t i = 0; i < step.grad.size(); ++i) {
    gradient.values[3 * i] = step.grad[i].x;
    gradient.values[3 * i + 1] = step.grad[i].y;
  }
  content.point_data.push_back(std::move(gradient));
  write_vtu_file(path, grid, content, encoding);
}

namespace {

std::filesystem::path series_step_path(const std::filesystem::path& base, std::size_t k) {
  char name[64];
  std::snprintf(name, sizeof name, "-%04zu.vtu", k);
  return base.parent_path() / (base.stem().string() + name);
}

}  // namespace

std::vector<std::string> solution_vtu_series_paths(const std::string& vtu_path, std::size_t steps) {
  const std::filesystem::path base(vtu_path);
  std::vector<std::string> paths;
  for (std::size_t k = 0; k < steps; ++k) paths.push_back(series_step_path(base, k).string());
  paths.push_back((base.parent_path() / (base.stem().string() + ".pvd")).string());
  paths.push_back(vtu_path);
  return paths;
}

void write_solution_vtu_series(const std::string& vtu_path, const Grid& grid, const Solution& solution,
                               Encoding encoding) {
  const std::filesystem::path base(vtu_path);
  const std::string stem = base.stem().string();
  std::string collection;
  for (std::size_t k = 0; k < solution.steps.size(); ++k) {
    const std::filesystem::path file = series_step_path(base, k);
    write_solution_vtu(file.string(), grid, solution.steps[k], encoding);
    char line[256];
    std::snprintf(line, sizeof line, "<DataSet timestep=\"%.17g\" part=\"0\" file=\"%s\"/>\n", solution.steps[k].time,
                  file.filename().string().c_str());
    collection += line;
  }
  write_file_atomic((base.parent_path() / (stem + ".pvd")).string(),
                    "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n" + collection +
                        "</Collection>\n</VTKFile>\n");
  write_solution_vtu(vtu_path, grid, solution.steps.back(), encoding);
}

}  // namespace offsetmesh::fem2d
