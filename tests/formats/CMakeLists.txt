# Stage-file formats: round trips, rejections, atomic writes, schemas.
offsetmesh_add_test(formats_test
  SOURCES format_samples.cpp round_trip_test.cpp rejection_test.cpp schema_test.cpp grid_speed_test.cpp mutation_test.cpp
    binary_encoding_test.cpp vtu_writer_test.cpp region_index_test.cpp p1_gradients_test.cpp
  LIBS offsetmesh_formats)

# The conformity checker every mesh test relies on.
offsetmesh_add_test(mesh_conformity_test SOURCES mesh_conformity_test.cpp)
