# Stress suite (tests/stress/README.md): random multiply connected domains, degenerate geometry,
# determinism and failure safety. The quick subset is CI; scripts/stress runs the full 2,000 domains
# with the stress_runner executable.
add_library(offsetmesh_stress STATIC stress_domains.cpp stress_check.cpp)
target_link_libraries(offsetmesh_stress PUBLIC offsetmesh_test_support offsetmesh_formats)

add_executable(stress_runner stress_runner.cpp)
target_link_libraries(stress_runner PRIVATE offsetmesh_stress)
set_target_properties(stress_runner PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

offsetmesh_add_test(stress_quick_test SOURCES stress_quick_test.cpp LIBS offsetmesh_stress)
offsetmesh_add_test(stress_degenerate_test SOURCES degenerate_test.cpp LIBS offsetmesh_stress)
offsetmesh_add_test(stress_determinism_test SOURCES determinism_test.cpp LIBS offsetmesh_stress)
foreach(t stress_runner stress_quick_test stress_degenerate_test stress_determinism_test)
  foreach(stage data_input pre_process mesh2d post_process)
    if(TARGET ${stage})
      add_dependencies(${t} ${stage})
    endif()
  endforeach()
endforeach()
