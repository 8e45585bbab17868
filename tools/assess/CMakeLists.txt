# assess: the physics size field, the convergence decision and the contour pictures (Module 6).
add_library(assess_lib
  assessment.cpp
  contour_plot.cpp
  convergence.cpp
  density_transfer.cpp
  exact_error.cpp
  gradient_size.cpp
  grid_fields.cpp
  hessian_recovery.cpp
  hessian_size.cpp
  size_gradation.cpp
  zz_estimator.cpp
)
target_link_libraries(assess_lib PUBLIC offsetmesh_formats)
if(TARGET offsetmesh_draw)
  target_link_libraries(assess_lib PUBLIC offsetmesh_draw)
else()
  # libcommon/mesh_picture.cpp not there yet: assess runs, and says it draws no pictures.
  target_compile_definitions(assess_lib PRIVATE OFFSETMESH_ASSESS_NO_PICTURES)
endif()

add_executable(assess main.cpp)
target_link_libraries(assess PRIVATE assess_lib)
