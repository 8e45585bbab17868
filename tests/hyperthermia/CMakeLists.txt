# The hyperthermia workflow (scripts/hyperthermia on data/hyperthermia) at low resolution: tissue
# interfaces preserved, the power factor within both limits, energy balance, transient heating.
offsetmesh_add_test(hyperthermia_test SOURCES hyperthermia_test.cpp LIBS offsetmesh_formats)
foreach(stage data_input pre_process mesh2d post_process fem2d assess)
  if(TARGET ${stage})
    add_dependencies(hyperthermia_test ${stage})
  endif()
endforeach()

# The paper's effect on the hyperthermia example: the adapted mesh is finer near the antennas and
# coarser far from them than the geometry-only mesh (scripts/edge-bands on two meshes).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME hyperthermia_edge_bands
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/edge_bands_test.py
    ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/edge_bands)
set_tests_properties(hyperthermia_edge_bands PROPERTIES LABELS hyperthermia)
