find_package(OpenCASCADE REQUIRED)
offsetmesh_add_test(data_input_imports_test
  SOURCES imports_test.cpp
  LIBS data_input_lib TKIGES TKXSBase TKBRep TKG3d TKG2d TKGeomBase TKGeomAlgo TKTopAlgo TKShHealing TKMath TKernel)
target_include_directories(data_input_imports_test SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
offsetmesh_add_test(triangle_export_test SOURCES triangle_export_test.cpp LIBS post_process_lib)
