add_library(data_input_lib STATIC
  bspline.cpp
  contours_import.cpp
  curve_discretisation.cpp
  curves.cpp
  data_input.cpp
  feature_size.cpp
  poly_import.cpp
  problem_reader.cpp
  region_seeds.cpp
)
target_link_libraries(data_input_lib PUBLIC offsetmesh_formats PRIVATE PkgConfig::MUPARSER)

add_executable(data_input main.cpp)
target_link_libraries(data_input PRIVATE data_input_lib)
