# Node deployment by normal offsetting (section 2 of the paper): one suite per step (steps test);
# the Fig. 3 fixture, whole-region invariants (inside, spacing, count, quality) on a square, a disk,
# an annulus, slits and fixed nodes, a plate under a 20x graded size field, and the 28 polygons of
# ../shared/cases/polygon-archive (regions test). About 1 s together in Release.
offsetmesh_add_test(deployment_steps_test
  SOURCES point_grid_test.cpp offset_layer_test.cpp distance_tolerance_test.cpp angle_tolerance_test.cpp
          self_intersection_test.cpp loop_boolean_test.cpp row_termination_test.cpp laplacian_smoothing_test.cpp
  LIBS mesh2d_lib)
offsetmesh_add_test(deployment_regions_test
  SOURCES deploy_regions_test.cpp fig3_test.cpp graded_plate_test.cpp polygon_archive_test.cpp
  LIBS mesh2d_lib)
