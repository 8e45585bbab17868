# libFuzzer targets, one per reader (fuzz/README.md). Needs clang: configure a separate build folder
# with CC=clang CXX=clang++ -DOFFSETMESH_BUILD_FUZZ=ON -DOFFSETMESH_BUILD_TESTS=OFF.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "OFFSETMESH_BUILD_FUZZ needs clang++ (libFuzzer); configure with CXX=clang++")
endif()

set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# offsetmesh_add_fuzzer(NAME [SOURCES reader sources...] LIBS ...): fuzz/fuzz_NAME.cpp -> bin/fuzz_NAME.
# A reader that is one self-contained source in a tool folder is compiled in directly (SOURCES), so
# that fuzzing it does not wait for the whole stage library to build.
function(offsetmesh_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp ${F_SOURCES})
  target_compile_options(fuzz_${name} PRIVATE ${_fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE ${_fuzz_flags})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

foreach(reader geometry boundary region_mesh grid density system solution region_index)
  offsetmesh_add_fuzzer(${reader} LIBS offsetmesh_formats)
endforeach()
set(_curve_sources ${PROJECT_SOURCE_DIR}/tools/data_input/curves.cpp ${PROJECT_SOURCE_DIR}/tools/data_input/bspline.cpp)
offsetmesh_add_fuzzer(poly SOURCES ${PROJECT_SOURCE_DIR}/tools/data_input/poly_import.cpp ${_curve_sources} LIBS offsetmesh_formats)
offsetmesh_add_fuzzer(contours SOURCES ${PROJECT_SOURCE_DIR}/tools/data_input/contours_import.cpp ${_curve_sources} LIBS offsetmesh_formats)
# The .node file beside a .poly whose vertex section is empty.
offsetmesh_add_fuzzer(node SOURCES ${PROJECT_SOURCE_DIR}/tools/data_input/poly_import.cpp ${_curve_sources} LIBS offsetmesh_formats)
# The problem reader needs the curve code and muparser: the whole data_input library.
offsetmesh_add_fuzzer(problem LIBS data_input_lib)
# The CAD and drawing imports share imported_loops.cpp; IGES goes through OpenCASCADE (the module
# liboffsetmesh_iges.so that data_input_lib opens, not instrumented itself).
foreach(reader iges svg gmsh)
  offsetmesh_add_fuzzer(${reader} LIBS data_input_lib)
endforeach()

# Coverage feedback and sanitizers inside the reader libraries too, not only in the harness.
foreach(lib offsetmesh_common offsetmesh_formats pre_process_lib post_process_lib data_input_lib)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  endif()
endforeach()
