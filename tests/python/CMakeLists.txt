# The Python module's tests (pytest, Debian's python3-pytest), one ctest per file so that ctest -j
# runs them side by side; the equality checks against the executables in two halves.
# The sanitizer build (OFFSETMESH_SANITIZE, scripts/test-sanitize turns OFFSETMESH_PYTHON_SANITIZER_TESTS
# on): the module is an ASan/UBSan-instrumented shared object that an uninstrumented python3 loads,
# which works with libasan and libubsan preloaded (LD_PRELOAD) and leak detection off (the
# interpreter never frees its own start-up allocations: 205 KB in 217 blocks reported at exit of a
# bare `import numpy`, and every allocation of the module has the interpreter's frames above it, so
# no suppression can tell the two apart). Checked: python3 with numpy, pytest, meshio and
# matplotlib imported under scripts/test-sanitize's ASAN_OPTIONS and UBSAN_OPTIONS with
# detect_leaks=0 appended, no report (gcc 12, Python 3.11). Run there: triangulate, errors, both
# halves of the equality checks and the meshio round trip. Left out there: the memory-growth bound
# (ASan's quarantine grows resident memory far past it: meaningless there, as the stress tests'
# bounds are) and the install test (the installed layout, which the sanitizers do not change). Their
# cost: docs/decisions.md#python-sanitizer-tests. The doc test skips docs/python.md's blocks there.
if(NOT TARGET offsetmesh_core)
  return()
endif()
if(OFFSETMESH_SANITIZE AND NOT OFFSETMESH_PYTHON_SANITIZER_TESTS)
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
if(NOT _no_pytest EQUAL 0)
  message(WARNING "offsetmesh: ${Python3_EXECUTABLE} has no pytest (Debian: python3-pytest); the Python module's tests are not registered")
  return()
endif()
set(_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "OFFSETMESH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "OFFSETMESH_BINARY_DIR=${PROJECT_BINARY_DIR}" "OFFSETMESH_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
if(OFFSETMESH_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE _asan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE _ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND _env "LD_PRELOAD=${_asan} ${_ubsan}")
endif()
function(offsetmesh_python_test name file)
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${_env};${ARGN}" LABELS python)
  if(OFFSETMESH_SANITIZE)  # the sanitizer options scripts/test-sanitize sets, leak detection off
    set_tests_properties(${name} PROPERTIES ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
  endif()
endfunction()
if(OFFSETMESH_SANITIZE)
  offsetmesh_python_test(python_equal_meshes_archive test_equal_meshes.py OFFSETMESH_CASES=archive)
  offsetmesh_python_test(python_equal_meshes_poly test_equal_meshes.py OFFSETMESH_CASES=poly)
  offsetmesh_python_test(python_triangulate test_triangulate.py)
  offsetmesh_python_test(python_errors test_errors.py)
  offsetmesh_python_test(python_meshio test_meshio.py)
  return()
endif()
offsetmesh_python_test(python_equal_meshes_poly test_equal_meshes.py OFFSETMESH_CASES=poly)
offsetmesh_python_test(python_equal_meshes_archive test_equal_meshes.py OFFSETMESH_CASES=archive)
offsetmesh_python_test(python_triangulate test_triangulate.py)
offsetmesh_python_test(python_errors test_errors.py)
offsetmesh_python_test(python_meshio test_meshio.py)
offsetmesh_python_test(python_many_calls test_many_calls.py)
offsetmesh_python_test(python_install test_install.py)
