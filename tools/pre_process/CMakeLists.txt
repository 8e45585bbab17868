# pre_process: the geometry file's segment graph -> one boundary file per material region + index.
find_package(CGAL REQUIRED)

add_library(pre_process_lib
  exact_predicates.cpp
  segment_graph.cpp
  geometry_validation.cpp
  face_extraction.cpp
  region_split.cpp
)
target_link_libraries(pre_process_lib PUBLIC offsetmesh_formats PRIVATE CGAL::CGAL)

add_executable(pre_process main.cpp)
target_link_libraries(pre_process PRIVATE pre_process_lib)
