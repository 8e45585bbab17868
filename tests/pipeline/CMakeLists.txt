# End-to-end runs of scripts/adapt on every external case and every data/ example. Each case is
# its own ctest test, so `ctest -j` spreads them over the cores.
offsetmesh_add_test(pipeline_test SOURCES pipeline_test.cpp LIBS offsetmesh_formats)
foreach(stage data_input pre_process mesh2d post_process fem2d assess)
  if(TARGET ${stage})
    add_dependencies(pipeline_test ${stage})
  endif()
endforeach()
offsetmesh_add_test(adapt_driver_test SOURCES adapt_driver_test.cpp LIBS offsetmesh_formats)
foreach(stage data_input pre_process mesh2d post_process)
  if(TARGET ${stage})
    add_dependencies(adapt_driver_test ${stage})
  endif()
endforeach()
