# One folder per pipeline stage. Each stage is a library target (<stage>_lib) that the tests link,
# and a thin executable built from main.cpp.
foreach(stage data_input pre_process mesh2d post_process fem2d assess)
  add_subdirectory(${stage})
endforeach()
