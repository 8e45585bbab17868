# mesh2d tests: size field, triangulation, quality figures, the executable. The deployment steps
# have their own suite in deployment/.
offsetmesh_add_test(mesh2d_size_field_test SOURCES size_field_test.cpp LIBS mesh2d_lib)
offsetmesh_add_test(mesh2d_triangulate_test SOURCES triangulate_test.cpp LIBS mesh2d_lib)
offsetmesh_add_test(mesh2d_quality_test SOURCES mesh2d_quality_test.cpp LIBS mesh2d_lib)
offsetmesh_add_test(mesh2d_insertion_order_test SOURCES insertion_order_test.cpp LIBS mesh2d_lib)
offsetmesh_add_test(mesh2d_loop_layout_test SOURCES loop_layout_test.cpp LIBS mesh2d_lib)
offsetmesh_add_test(mesh2d_tool_test SOURCES mesh2d_tool_test.cpp LIBS mesh2d_lib)
add_dependencies(mesh2d_tool_test mesh2d)
add_subdirectory(deployment)
offsetmesh_add_test(mesh2d_quality_pass_test SOURCES quality_pass_test.cpp LIBS mesh2d_lib)
offsetmesh_add_test(mesh2d_fixed_nodes_test SOURCES fixed_nodes_test.cpp LIBS mesh2d_lib)
offsetmesh_add_test(mesh2d_metric_mesh_test SOURCES metric_mesh_test.cpp LIBS mesh2d_lib)
