offsetmesh_add_test(pre_process_region_split_test SOURCES region_split_test.cpp LIBS pre_process_lib)

# Every external case through the data_input and pre_process executables, checked against an
# independent Triangle-like domain (CGAL constrained Delaunay triangulation with flood fills).
find_package(CGAL REQUIRED)
offsetmesh_add_test(pre_process_shared_cases_test SOURCES shared_cases_test.cpp LIBS pre_process_lib CGAL::CGAL)
foreach(stage data_input pre_process)
  if(TARGET ${stage})
    add_dependencies(pre_process_shared_cases_test ${stage})
  endif()
endforeach()
