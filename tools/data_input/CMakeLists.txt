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
# OpenCASCADE (about 20 MB and 0.03 CPU s to load) is linked only by the IGES module, which
# iges_import.cpp opens on the first IGES file: the other inputs, and every other run, never load it.
find_package(OpenCASCADE REQUIRED)
include(GNUInstallDirs)
add_library(offsetmesh_iges MODULE iges_occt.cpp)
set_target_properties(offsetmesh_iges PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                                                 CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(offsetmesh_iges PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(offsetmesh_iges SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(offsetmesh_iges PRIVATE TKIGES TKXSBase TKBRep TKG3d TKG2d TKGeomBase TKGeomAlgo TKTopAlgo TKShHealing TKMath TKernel)
install(TARGETS offsetmesh_iges LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/offsetmesh)
add_dependencies(data_input_lib offsetmesh_iges)
target_link_libraries(data_input_lib PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(data_input_lib PRIVATE
  OFFSETMESH_IGES_MODULE_LIBDIR="${CMAKE_INSTALL_LIBDIR}/offsetmesh"
  OFFSETMESH_IGES_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/offsetmesh/liboffsetmesh_iges.so"
  OFFSETMESH_IGES_MODULE_BUILT="$<TARGET_FILE:offsetmesh_iges>")

add_executable(data_input main.cpp)
target_link_libraries(data_input PRIVATE data_input_lib)
