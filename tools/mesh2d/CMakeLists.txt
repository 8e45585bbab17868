# mesh2d: node deployment by normal offsetting, then a constrained Delaunay triangulation.
# mesh2d_lib holds every stage source (size field, deployment steps, triangulation, quality, the
# stage as a function); the executable is the thin main.cpp over it. GLOB so that each engineer's
# new files in this folder are picked up without editing this list.
find_package(CGAL REQUIRED)

file(GLOB mesh2d_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM mesh2d_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

add_library(mesh2d_lib ${mesh2d_sources})
target_link_libraries(mesh2d_lib PUBLIC offsetmesh_formats CGAL::CGAL)

add_executable(mesh2d main.cpp)
target_link_libraries(mesh2d PRIVATE mesh2d_lib)
