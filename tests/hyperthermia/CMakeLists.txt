# The hyperthermia workflow (scripts/hyperthermia on data/hyperthermia) at low resolution: tissue
# interfaces preserved, the power factor within both limits, energy balance, transient heating.
offsetmesh_add_test(hyperthermia_test SOURCES hyperthermia_test.cpp LIBS offsetmesh_formats)
foreach(stage data_input pre_process mesh2d post_process fem2d assess)
  if(TARGET ${stage})
    add_dependencies(hyperthermia_test ${stage})
  endif()
endforeach()
