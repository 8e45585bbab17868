# Node deployment by normal offsetting (section 2 of the paper): one suite per step, the Fig. 3
# fixture, and whole-region invariants (inside, spacing, count) on a square, a disk and an annulus.
offsetmesh_add_test(deployment_steps_test
  SOURCES segment_grid_test.cpp offset_layer_test.cpp distance_tolerance_test.cpp angle_tolerance_test.cpp
          self_intersection_test.cpp loop_boolean_test.cpp row_termination_test.cpp laplacian_smoothing_test.cpp
  LIBS mesh2d_lib)
offsetmesh_add_test(deployment_regions_test
  SOURCES deploy_regions_test.cpp fig3_test.cpp graded_plate_test.cpp polygon_archive_test.cpp
  LIBS mesh2d_lib)
