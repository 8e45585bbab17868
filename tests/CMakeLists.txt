include(GoogleTest)

# Test support shared by the suites: locating ../shared/cases, mesh conformity checks, quality
# outside sharp input corners.
add_library(offsetmesh_test_support support/test_paths.cpp)
file(GLOB _support_extra CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/mesh_conformity.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/corner_quality.cpp)
target_sources(offsetmesh_test_support PRIVATE ${_support_extra})
target_link_libraries(offsetmesh_test_support PUBLIC offsetmesh_formats GTest::gtest)
target_compile_definitions(offsetmesh_test_support PUBLIC
  OFFSETMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OFFSETMESH_BINARY_DIR="${PROJECT_BINARY_DIR}")

# offsetmesh_add_test(NAME SOURCES... LIBS ...): one GoogleTest executable, tests discovered by ctest.
function(offsetmesh_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE offsetmesh_test_support ${T_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(dir libcommon formats tools/data_input tools/pre_process tools/mesh2d tools/post_process tools/fem2d tools/assess pipeline hyperthermia stress fuzz_regressions docs solver_contract workflow python)
  add_subdirectory(${dir})
endforeach()
