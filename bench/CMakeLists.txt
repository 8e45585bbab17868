# Benchmarks (Google Benchmark): built with -DOFFSETMESH_BUILD_BENCH=ON, never run as tests.
find_package(benchmark REQUIRED)

add_executable(mesh2d_bench mesh2d_bench.cpp)
target_link_libraries(mesh2d_bench PRIVATE mesh2d_lib benchmark::benchmark)

# fem2d: assemble + factor + solve at 10k / 100k / 1M nodes; bench/fem2d_vs_freefem.sh runs it
# beside FreeFem++ on the same problem.
if(TARGET fem2d_lib)
  add_executable(fem2d_bench fem2d_bench.cpp)
  target_link_libraries(fem2d_bench PRIVATE fem2d_lib)
endif()

# CGAL Mesh_2 on a Triangle .poly domain: bench/compare_meshers.py runs it beside mesh2d and gmsh.
find_package(CGAL REQUIRED)
add_executable(cgal_mesh2_poly cgal_mesh2_poly.cpp)
target_link_libraries(cgal_mesh2_poly PRIVATE CGAL::CGAL)
