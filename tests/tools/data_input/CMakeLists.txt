offsetmesh_add_test(data_input_test
  SOURCES
    curve_discretisation_test.cpp
    feature_size_test.cpp
    import_test.cpp
    loop_nesting_test.cpp
    problem_errors_test.cpp
    shared_cases_test.cpp
    data_input_cli_test.cpp
    wedge_spacing_test.cpp
    boundary_resampling_test.cpp
    metric_resampling_test.cpp
  LIBS data_input_lib)
add_subdirectory(imports)
