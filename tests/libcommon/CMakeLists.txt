# libcommon, the stage-free library: expressions, atomic output sets, the output-task runner,
# number texts, logging and timers, the segment grid, the size field; the mesh picture (cairo) in its own executable.
offsetmesh_add_test(libcommon_test
  SOURCES expression_test.cpp output_set_test.cpp output_tasks_test.cpp number_text_test.cpp log_test.cpp
          segment_grid_test.cpp size_field_test.cpp
  LIBS offsetmesh_common)
offsetmesh_add_test(mesh_picture_test SOURCES mesh_picture_test.cpp LIBS offsetmesh_draw PkgConfig::CAIRO)
