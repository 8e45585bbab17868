# Benchmarks (Google Benchmark): built with -DOFFSETMESH_BUILD_BENCH=ON, never run as tests.
find_package(benchmark REQUIRED)

add_executable(mesh2d_bench mesh2d_bench.cpp)
target_link_libraries(mesh2d_bench PRIVATE mesh2d_lib benchmark::benchmark)
