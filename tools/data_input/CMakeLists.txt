add_library(data_input_lib STATIC
  boundary_resampling.cpp
  bspline.cpp
  contours_import.cpp
  curve_discretisation.cpp
  curves.cpp
  data_input.cpp
  feature_size.cpp
  gmsh_import.cpp
  iges_import.cpp
  imported_loops.cpp
  metric_resampling.cpp
  poly_import.cpp
  problem_reader.cpp
  region_seeds.cpp
  shared_edges.cpp
  svg_import.cpp
)
target_link_libraries(data_input_lib PUBLIC offsetmesh_formats)
# The gap search's R-tree (feature_size.cpp) is header-only Boost.Geometry.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(data_input_lib PRIVATE Boost::headers)
find_package(OpenCASCADE REQUIRED)
target_include_directories(data_input_lib SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(data_input_lib PRIVATE TKIGES TKXSBase TKBRep TKG3d TKG2d TKGeomBase TKGeomAlgo TKTopAlgo TKShHealing TKMath TKernel)

add_executable(data_input main.cpp)
target_link_libraries(data_input PRIVATE data_input_lib)
