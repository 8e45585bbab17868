# The Snakemake batch workflow (workflow/Snakefile) on a small batch with one broken input: meshes
# equal to scripts/adapt's, the broken one listed, a resumed batch skips finished problems.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME workflow_batch COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/workflow_test.py
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(workflow_batch PROPERTIES LABELS workflow TIMEOUT 300)
