add_library(offsetmesh_common
  atomic_file.cpp
  cli.cpp
  geometry.cpp
  json_file.cpp
  log.cpp
)
target_include_directories(offsetmesh_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(offsetmesh_common PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen CLI11::CLI11)
