# Real consumers (gmsh is in the pipeline tests; here meshio, VTK and FreeFem++) read the
# exports of the real executables on a small case.
offsetmesh_add_test(consumers_test SOURCES consumers_test.cpp LIBS offsetmesh_formats)
foreach(stage data_input pre_process mesh2d post_process fem2d)
  if(TARGET ${stage})
    add_dependencies(consumers_test ${stage})
  endif()
endforeach()
