add_library(offsetmesh_formats
  json_io.cpp
  name_check.cpp
  mesh_topology.cpp
  encoding.cpp
  vtu_writer.cpp
  boundary_file.cpp
  density_file.cpp
  geometry_file.cpp
  grid_file.cpp
  p1_gradients.cpp
  region_index_file.cpp
  region_mesh_file.cpp
  solution_file.cpp
  physics_json.cpp
  system_file.cpp
)
target_link_libraries(offsetmesh_formats PUBLIC offsetmesh_common PRIVATE PkgConfig::MUPARSER)
