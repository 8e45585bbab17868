# fem2d: the heat conduction stage. fem2d_lib holds the phases (tests link it); main.cpp is thin.
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)

add_library(fem2d_lib
  assembly.cpp
  boundary_conditions.cpp
  distributed_solve.cpp
  fem2d_stage.cpp
  heat_balance.cpp
  heat_model.cpp
  heat_solver.cpp
  linear_solver.cpp
  solution_vtu.cpp
  sources.cpp
  transient.cpp
)
target_include_directories(fem2d_lib PUBLIC ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(fem2d_lib PUBLIC offsetmesh_formats offsetmesh_common
                      ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

# hypre (Debian's libhypre-dev is built with MPI; fem2d uses it on one process).
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
find_library(HYPRE_LIBRARY NAMES HYPRE)
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
if(HYPRE_INCLUDE_DIR AND HYPRE_LIBRARY AND MPI_CXX_FOUND)
  target_include_directories(fem2d_lib SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})  # SYSTEM: the internal _hypre_parcsr_mv.h warns
  target_link_libraries(fem2d_lib PUBLIC ${HYPRE_LIBRARY} MPI::MPI_CXX)
  target_compile_definitions(fem2d_lib PRIVATE OFFSETMESH_HAVE_HYPRE)
else()
  message(WARNING "fem2d: hypre or MPI not found; --solver amg falls back to Eigen CG with incomplete Cholesky")
endif()

add_executable(fem2d main.cpp)
target_link_libraries(fem2d PRIVATE fem2d_lib)
