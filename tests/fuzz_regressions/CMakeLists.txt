# Inputs the fuzzers (fuzz/) found or that guard the same contract: every file under
# inputs/<reader>/ must make that reader return or throw InputError, never crash.
offsetmesh_add_test(fuzz_regressions_test
  SOURCES fuzz_regressions_test.cpp
  LIBS offsetmesh_formats pre_process_lib post_process_lib data_input_lib)
