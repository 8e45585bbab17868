# libcommon's own units.
offsetmesh_add_test(output_tasks_test SOURCES output_tasks_test.cpp LIBS offsetmesh_common)
