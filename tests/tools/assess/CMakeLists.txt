offsetmesh_add_test(assess_size_rules_test SOURCES size_rules_test.cpp LIBS assess_lib)
offsetmesh_add_test(assess_zz_estimator_test SOURCES zz_estimator_test.cpp LIBS assess_lib)
offsetmesh_add_test(assess_density_transfer_test SOURCES density_transfer_test.cpp LIBS assess_lib)
offsetmesh_add_test(assess_tool_test SOURCES assess_tool_test.cpp LIBS assess_lib PkgConfig::CAIRO)
# The tool test runs the executable.
add_dependencies(assess_tool_test assess)
# The blade loop runs scripts/adapt over every stage.
offsetmesh_add_test(assess_blade_loop_test SOURCES blade_loop_test.cpp LIBS offsetmesh_common)
foreach(stage data_input pre_process mesh2d post_process fem2d assess)
  if(TARGET ${stage})
    add_dependencies(assess_blade_loop_test ${stage})
  endif()
endforeach()
offsetmesh_add_test(assess_hessian_test SOURCES hessian_test.cpp LIBS assess_lib)
