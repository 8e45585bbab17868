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

# The executable: exit codes, messages, atomic outputs, determinism.
offsetmesh_add_test(pre_process_tool_test SOURCES pre_process_tool_test.cpp LIBS pre_process_lib)
if(TARGET pre_process)
  add_dependencies(pre_process_tool_test pre_process)
endif()
if(TARGET data_input)
  add_dependencies(pre_process_tool_test data_input)  # the seed and contour warnings start from a .poly and a contours file
endif()
