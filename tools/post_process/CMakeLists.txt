# Boost.Graph (header-only): its cuthill_mckee_ordering is the reference numbering in the RCM tests.
find_package(Boost 1.74 REQUIRED)

add_library(post_process_lib
  merge_regions.cpp
  medit_export.cpp
  msh_export.cpp
  post_process.cpp
  rcm_ordering.cpp
  triangle_export.cpp
  vtu_export.cpp
)
target_link_libraries(post_process_lib PUBLIC offsetmesh_formats offsetmesh_draw Boost::headers)

add_executable(post_process main.cpp)
target_link_libraries(post_process PRIVATE post_process_lib)
