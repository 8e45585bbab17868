# End-to-end runs of scripts/adapt on every external case and every data/ example. Each case is
# its own ctest test, so `ctest -j` spreads them over the cores.
offsetmesh_add_test(pipeline_test SOURCES pipeline_test.cpp LIBS offsetmesh_formats)
foreach(stage data_input pre_process mesh2d post_process fem2d assess)
  if(TARGET ${stage})
    add_dependencies(pipeline_test ${stage})
  endif()
endforeach()
offsetmesh_add_test(adapt_driver_test SOURCES adapt_driver_test.cpp LIBS offsetmesh_formats)
foreach(stage data_input pre_process mesh2d post_process fem2d assess)
  if(TARGET ${stage})
    add_dependencies(adapt_driver_test ${stage})
  endif()
endforeach()
offsetmesh_add_test(adaptive_loop_test SOURCES adaptive_loop_test.cpp LIBS offsetmesh_formats)
foreach(stage data_input pre_process mesh2d post_process fem2d assess)
  if(TARGET ${stage})
    add_dependencies(adaptive_loop_test ${stage})
  endif()
endforeach()
offsetmesh_add_test(names_join_test SOURCES names_join_test.cpp LIBS offsetmesh_formats)
foreach(stage data_input pre_process mesh2d post_process fem2d assess)
  add_dependencies(names_join_test ${stage})
endforeach()
add_subdirectory(consumers)
# The drivers under faults and hostile input (Python stdlib unittest): ownership of OUTDIR, the
# lock, signals, resume by content, warnings, non-UTF-8, solver commands, --method.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
# One ctest test per test class (read from the file, so a new class is never left out), so that
# `ctest -j` runs them side by side.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/driver_faults_test.py _fault_classes REGEX "^class [A-Za-z]+\\(unittest")
string(REGEX REPLACE "class ([A-Za-z]+)\\(unittest[^;]*" "\\1" _fault_classes "${_fault_classes}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/driver_faults_test.py)
foreach(group ${_fault_classes})
  add_test(NAME driver_faults_test.${group}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/driver_faults_test.py ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/bin ${PROJECT_BINARY_DIR}/test-scratch/driver_faults_test ${group})
endforeach()

# Makefile.pipeline's loop against scripts/adapt, its options stamps and its errors (Python).
add_test(NAME make_loop_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_loop_test.py ${PROJECT_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test-scratch/make_loop
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

offsetmesh_add_test(common_options_test SOURCES common_options_test.cpp LIBS offsetmesh_common)
foreach(stage data_input pre_process mesh2d post_process fem2d assess)
  if(TARGET ${stage})
    add_dependencies(common_options_test ${stage})
  endif()
endforeach()

# Physics resolution 0 is geometry only, boundary conditions or not: scripts/adapt and make (Python).
add_test(NAME geometry_only_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/geometry_only_test.py ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/bin ${PROJECT_BINARY_DIR}/test-scratch/geometry_only_test)

# A steep front across a material interface: the interface follows the density (--boundary adaptive).
offsetmesh_add_test(interface_front_test SOURCES interface_front_test.cpp LIBS offsetmesh_formats)
foreach(stage data_input pre_process mesh2d post_process fem2d assess)
  if(TARGET ${stage})
    add_dependencies(interface_front_test ${stage})
  endif()
endforeach()
