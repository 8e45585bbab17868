# A solver written from docs/solver-stage.md alone (spec_solver.py) against fem2d (Python).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME solver_contract_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/spec_solver_test.py ${PROJECT_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test-scratch/solver_contract
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# scripts/adapt and scripts/hyperthermia with --solver "python3 tests/solver_contract/spec_solver.py":
# report.json names it, the first grid's solution is fem2d's, a broken solver is refused (Python).
add_test(NAME solver_command_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/solver_command_test.py ${PROJECT_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test-scratch/solver_command
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
