// Test meshes: structured lattice regions whose boundary nodes carry geometry point ids of one
// global lattice, so neighbouring regions share interface nodes exactly as pre_process writes them.
#pragma once

#include "formats/region_mesh_file.hpp"

namespace offsetmesh::test {

// Region of lattice cells i0 <= i < i1, 0 <= j < ny with spacing h. Global lattice point (i, j) has
// geometry id j * id_stride + i. Boundary edges on x = i0*h or x = i1*h that are shared with a
// neighbour (interface_left / interface_right) get group 0, the rest group 1 ("wall").
inline RegionMesh lattice_region(int region_id, int i0, int i1, int ny, double h, int id_stride,
                                 bool interface_left, bool interface_right) {
  RegionMesh m;
  m.region_id = region_id;
  m.region_name = "region-" + std::to_string(region_id);
  m.material = {region_id, "material-" + std::to_string(region_id)};
  m.groups = {{1, "wall"}};
  const int nx = i1 - i0;
  auto local = [&](int i, int j) { return j * (nx + 1) + (i - i0); };
  for (int j = 0; j <= ny; ++j)
    for (int i = i0; i <= i1; ++i) {
      m.nodes.push_back({i * h, j * h});
      const bool on_boundary = i == i0 || i == i1 || j == 0 || j == ny;
      m.origin.push_back(on_boundary ? NodeOrigin::boundary : NodeOrigin::layer);
      m.layer.push_back(on_boundary ? 0 : 1);
      m.boundary_ids.push_back(on_boundary ? long(j) * id_stride + i : -1);
    }
  for (int j = 0; j < ny; ++j)
    for (int i = i0; i < i1; ++i) {
      m.triangles.push_back({local(i, j), local(i + 1, j), local(i + 1, j + 1)});
      m.triangles.push_back({local(i, j), local(i + 1, j + 1), local(i, j + 1)});
    }
  for (int i = i0; i < i1; ++i) {
    m.boundary_edges.push_back({local(i, 0), local(i + 1, 0), 1});
    m.boundary_edges.push_back({local(i + 1, ny), local(i, ny), 1});
  }
  for (int j = 0; j < ny; ++j) {
    m.boundary_edges.push_back({local(i1, j), local(i1, j + 1), interface_right ? 0 : 1});
    m.boundary_edges.push_back({local(i0, j + 1), local(i0, j), interface_left ? 0 : 1});
  }
  return m;
}

}  // namespace offsetmesh::test
