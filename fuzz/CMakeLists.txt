# libFuzzer targets, one per reader (fuzz/README.md). Needs clang: configure a separate build folder
# with CC=clang CXX=clang++ -DOFFSETMESH_BUILD_FUZZ=ON -DOFFSETMESH_BUILD_TESTS=OFF.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "OFFSETMESH_BUILD_FUZZ needs clang++ (libFuzzer); configure with CXX=clang++")
endif()

set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# offsetmesh_add_fuzzer(NAME LIBS...): fuzz/fuzz_NAME.cpp -> bin/fuzz_NAME
function(offsetmesh_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE ${_fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE ${_fuzz_flags})
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

foreach(reader geometry boundary region_mesh grid density system solution)
  offsetmesh_add_fuzzer(${reader} offsetmesh_formats)
endforeach()
offsetmesh_add_fuzzer(region_index_pre pre_process_lib)
offsetmesh_add_fuzzer(region_index_post post_process_lib)
foreach(reader poly problem contours)
  offsetmesh_add_fuzzer(${reader} data_input_lib)
endforeach()

# Coverage feedback and sanitizers inside the reader libraries too, not only in the harness.
foreach(lib offsetmesh_common offsetmesh_formats pre_process_lib post_process_lib data_input_lib)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  endif()
endforeach()
