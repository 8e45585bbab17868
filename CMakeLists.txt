cmake_minimum_required(VERSION 3.25)
project(offsetmesh VERSION 0.1.0 LANGUAGES CXX)

# Release by default: meshing and solving are the point of this project.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(OFFSETMESH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OFFSETMESH_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(OFFSETMESH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

if(OFFSETMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra)

find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Threads REQUIRED)

add_compile_definitions(OFFSETMESH_VERSION="${PROJECT_VERSION}")

add_subdirectory(libcommon)
add_subdirectory(formats)
add_subdirectory(tools)
add_subdirectory(python)  # the Python module (docs/python.md), when pybind11 is found

if(OFFSETMESH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(OFFSETMESH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

install(DIRECTORY scripts/ DESTINATION share/offsetmesh/scripts USE_SOURCE_PERMISSIONS)
install(DIRECTORY docs/ DESTINATION share/doc/offsetmesh OPTIONAL)
install(DIRECTORY formats/ DESTINATION share/doc/offsetmesh/formats FILES_MATCHING PATTERN "*.md" PATTERN "*.json")
install(FILES formats/stage_file.py DESTINATION share/offsetmesh/formats)  # read by the drivers (driver_core.py) for binary stage files

option(OFFSETMESH_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see fuzz/README.md)" OFF)
if(OFFSETMESH_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Install: the six tools and the driver in PREFIX/bin (cmake --install build --prefix P); a Debian
# package with CPack (cd build && cpack -G DEB).
install(TARGETS data_input pre_process mesh2d post_process fem2d assess RUNTIME DESTINATION bin)
install(PROGRAMS scripts/adapt scripts/hyperthermia DESTINATION bin)
install(FILES scripts/driver_core.py DESTINATION bin)  # the drivers' shared module, imported from beside them
install(DIRECTORY scripts/solvers DESTINATION bin USE_SOURCE_PERMISSIONS)
install(DIRECTORY data/ DESTINATION share/offsetmesh/data)
set(CPACK_PACKAGE_NAME offsetmesh)
set(CPACK_PACKAGE_VENDOR "offsetmesh")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Adaptive 2D finite-element meshing by normal offsetting (Sullivan & Zhang 1997)")
set(CPACK_PACKAGE_CONTACT "offsetmesh maintainers")
set(CPACK_GENERATOR "DEB;TGZ")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)
