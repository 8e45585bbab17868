add_library(offsetmesh_common
  atomic_file.cpp
  cli.cpp
  coordinate_range.cpp
  encoding.cpp
  expression.cpp
  geometry.cpp
  number_text.cpp
  json_file.cpp
  log.cpp
  output_set.cpp
  output_tasks.cpp
  segment_grid.cpp
  size_field.cpp
)
target_include_directories(offsetmesh_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(offsetmesh_common PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen CLI11::CLI11)
# The expression type (expression.cpp) compiles muparser expressions.
target_link_libraries(offsetmesh_common PRIVATE PkgConfig::MUPARSER)

# Headless drawing of meshes and contours (cairo), shared by post_process and assess.
add_library(offsetmesh_draw mesh_picture.cpp)
target_link_libraries(offsetmesh_draw PUBLIC offsetmesh_common PkgConfig::CAIRO)
