add_library(fem2d_test_grids STATIC test_grids.cpp)
target_link_libraries(fem2d_test_grids PUBLIC fem2d_lib offsetmesh_formats)

offsetmesh_add_test(fem2d_manufactured_test SOURCES manufactured_test.cpp LIBS fem2d_test_grids)
offsetmesh_add_test(fem2d_transient_test SOURCES transient_test.cpp LIBS fem2d_test_grids)
offsetmesh_add_test(fem2d_heat_balance_test SOURCES heat_balance_test.cpp LIBS fem2d_test_grids)
offsetmesh_add_test(fem2d_stage_test SOURCES stage_test.cpp LIBS fem2d_test_grids)
add_dependencies(fem2d_stage_test fem2d)
offsetmesh_add_test(fem2d_freefem_test SOURCES freefem_test.cpp LIBS fem2d_test_grids)
offsetmesh_add_test(fem2d_linear_solver_test SOURCES linear_solver_test.cpp LIBS fem2d_test_grids)
offsetmesh_add_test(fem2d_assembly_test SOURCES assembly_test.cpp LIBS fem2d_test_grids)

# FreeFem++ against fem2d on the data/ examples and the plate with physics of every kind (Python).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME fem2d_freefem_cases_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/freefem_cases_test.py ${PROJECT_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test-scratch/fem2d_freefem_cases
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# fem2d on two MPI ranks against one (Python; mpiexec from CMake's FindMPI, run by tools/fem2d).
# Only in a build with hypre and MPI: without them fem2d runs on one rank and refuses more.
# Under the sanitizer build the test runs its fem2d processes with ASan's leak detection off (ASan
# and UBSan stay on): Open MPI's dlclose'd components leave "<unknown module>" leak stacks that no
# suppression matches (as scripts/test-sanitize's pass for the one-rank hypre tests).
if(HYPRE_INCLUDE_DIR AND HYPRE_LIBRARY AND MPIEXEC_EXECUTABLE)
  add_test(NAME fem2d_mpi_ranks_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_ranks_test.py ${PROJECT_BINARY_DIR}/bin
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test-scratch/fem2d_mpi_ranks ${MPIEXEC_EXECUTABLE}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  message(STATUS "fem2d_mpi_ranks_test not registered: no hypre or no MPI launcher (mpiexec)")
endif()
