#include "tools/fem2d/solution_vtu.hpp"

#include <cstdio>
#include <filesystem>
#include <ostream>

#include "libcommon/atomic_file.hpp"

namespace offsetmesh::fem2d {

void write_solution_vtu(const std::string& path, const Grid& grid, const SolutionStep& step) {
  write_file_atomic(path, [&](std::ostream& out) {
    out.precision(17);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << grid.nodes.size() << "\" NumberOfCells=\""
        << grid.triangles.size() << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const Vec2& p : grid.nodes) out << p.x << ' ' << p.y << " 0\n";
    out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const Triangle& t : grid.triangles) out << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t e = 0; e < grid.triangles.size(); ++e) out << 3 * (e + 1) << '\n';
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t e = 0; e < grid.triangles.size(); ++e) out << "5\n";
    out << "</DataArray>\n</Cells>\n<PointData Scalars=\"temperature\" Vectors=\"gradient\">\n"
        << "<DataArray type=\"Float64\" Name=\"temperature\" format=\"ascii\">\n";
    for (double v : step.T) out << v << '\n';
    out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"gradient\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const Vec2& g : step.grad) out << g.x << ' ' << g.y << " 0\n";
    out << "</DataArray>\n</PointData>\n<CellData Scalars=\"material\">\n"
        << "<DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">\n";
    for (int m : grid.triangle_material) out << m << '\n';
    out << "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  });
}

void write_solution_vtu_series(const std::string& vtu_path, const Grid& grid, const Solution& solution) {
  const std::filesystem::path base(vtu_path);
  const std::string stem = base.stem().string();
  std::string collection;
  for (std::size_t k = 0; k < solution.steps.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "-%04zu.vtu", k);
    const std::filesystem::path file = base.parent_path() / (stem + name);
    write_solution_vtu(file.string(), grid, solution.steps[k]);
    char line[256];
    std::snprintf(line, sizeof line, "<DataSet timestep=\"%.17g\" part=\"0\" file=\"%s\"/>\n", solution.steps[k].time,
                  file.filename().string().c_str());
    collection += line;
  }
  write_file_atomic((base.parent_path() / (stem + ".pvd")).string(),
                    "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n" + collection +
                        "</Collection>\n</VTKFile>\n");
  write_solution_vtu(vtu_path, grid, solution.steps.back());
}

}  // namespace offsetmesh::fem2d
