# The Python module `offsetmesh` (docs/python.md): a pybind11 extension, offsetmesh._core, over the
# stage libraries (data_input_lib, pre_process_lib, mesh2d_lib, post_process_lib), and the pure-Python
# package around it (offsetmesh/*.py). Built into build/python/offsetmesh (PYTHONPATH=build/python),
# installed into PREFIX/lib/python3.X/site-packages (OFFSETMESH_PYTHON_INSTALL_DIR).
# The interpreter (for the module's ABI and for every Python test) must import numpy: a python3
# first on PATH without it (a pyenv shim) is passed over for the system's /usr/bin/python3
# (Debian's python3-numpy). -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE)
  find_program(_python_on_path NAMES python3 NO_CACHE)
  foreach(candidate ${_python_on_path} /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "import numpy" RESULT_VARIABLE _no_numpy OUTPUT_QUIET ERROR_QUIET)
    if(_no_numpy EQUAL 0)
      set(Python3_EXECUTABLE ${candidate} CACHE FILEPATH "The Python interpreter (with numpy)")
      break()
    endif()
  endforeach()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
# Under OFFSETMESH_SANITIZE the module is built only for its sanitizer tests (tests/python/CMakeLists.txt
# lists them; scripts/test-sanitize turns them on); the doc test skips docs/python.md's blocks there.
option(OFFSETMESH_PYTHON_SANITIZER_TESTS "Under OFFSETMESH_SANITIZE, build the module and run a subset of its tests with libasan preloaded (scripts/test-sanitize turns it on)" OFF)
set(_python_default OFF)
if(pybind11_FOUND AND Python3_Development.Module_FOUND AND (NOT OFFSETMESH_SANITIZE OR OFFSETMESH_PYTHON_SANITIZER_TESTS))
  set(_python_default ON)
endif()
option(OFFSETMESH_BUILD_PYTHON "Build the Python module offsetmesh (needs pybind11: Debian's pybind11-dev)" ${_python_default})
if(NOT OFFSETMESH_BUILD_PYTHON)
  message(STATUS "offsetmesh: the Python module is not built (pybind11 or Python's headers not found)")
  return()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# A Python extension is a shared object: the static stage libraries it links are compiled
# position-independent (the tools built from them too; their meshes are the same).
foreach(lib offsetmesh_common offsetmesh_formats offsetmesh_draw data_input_lib pre_process_lib mesh2d_lib post_process_lib)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()

set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/offsetmesh)
pybind11_add_module(offsetmesh_core MODULE src/core.cpp)
set_target_properties(offsetmesh_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(offsetmesh_core PRIVATE data_input_lib pre_process_lib mesh2d_lib post_process_lib)

# The pure-Python files, copied beside the extension at build time, and _paths.py telling the
# package where the tools and scripts/adapt are (the build tree's, or the installed prefix's).
file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/offsetmesh/*.py)
set(copied)
foreach(src ${python_sources})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${package_dir}/${name}
                     DEPENDS ${src} COMMENT "offsetmesh: ${name}")
  list(APPEND copied ${package_dir}/${name})
endforeach()
file(GENERATE OUTPUT ${package_dir}/_paths.py CONTENT
     "# Written by CMake: where the tools and the driver are (this build tree).\ntool_dir = r'$<TARGET_FILE_DIR:mesh2d>'\nscript_dir = r'${PROJECT_SOURCE_DIR}/scripts'\n")
add_custom_target(offsetmesh_python ALL DEPENDS ${copied})
add_dependencies(offsetmesh_core offsetmesh_python)

set(OFFSETMESH_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the offsetmesh Python package, relative to the prefix")
install(TARGETS offsetmesh_core LIBRARY DESTINATION ${OFFSETMESH_PYTHON_INSTALL_DIR}/offsetmesh COMPONENT python)
# The IGES import's OpenCASCADE module, found beside the extension (tools/data_input/iges_import.cpp).
install(TARGETS offsetmesh_iges LIBRARY DESTINATION ${OFFSETMESH_PYTHON_INSTALL_DIR}/offsetmesh COMPONENT python)
install(FILES ${python_sources} DESTINATION ${OFFSETMESH_PYTHON_INSTALL_DIR}/offsetmesh COMPONENT python)
# Installed: the tools and the driver in PREFIX/bin (the top-level install rules), found from the
# package's own place, so that `cmake --install build --prefix P` works for any P.
string(REGEX MATCHALL "[^/]+" install_parts "${OFFSETMESH_PYTHON_INSTALL_DIR}/offsetmesh")
list(LENGTH install_parts install_depth)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/paths.install.py
     "# Written by CMake: where the tools and the driver are (the installed prefix's bin).\n"
     "import os as _os\n"
     "tool_dir = _os.path.normpath(_os.path.join(_os.path.dirname(__file__), *(['..'] * ${install_depth}), 'bin'))\n"
     "script_dir = tool_dir\n")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/paths.install.py DESTINATION ${OFFSETMESH_PYTHON_INSTALL_DIR}/offsetmesh
        RENAME _paths.py COMPONENT python)
