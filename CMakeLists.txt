cmake_minimum_required(VERSION 3.13)

find_package(deal.II 9.4 REQUIRED
  HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
if(NOT DEAL_II_WITH_TRILINOS OR NOT DEAL_II_WITH_P4EST OR NOT DEAL_II_WITH_MPI
   OR NOT DEAL_II_WITH_SUNDIALS)
  message(FATAL_ERROR "vbe needs deal.II with Trilinos, p4est, MPI and SUNDIALS")
endif()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Release or Debug" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

deal_ii_initialize_cached_variables()
project(vbe CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The library: everything but the command line.
file(GLOB_RECURSE VBE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cc)
list(FILTER VBE_SOURCES EXCLUDE REGEX ".*/src/app/.*")
add_library(vbe_core STATIC ${VBE_SOURCES})
target_include_directories(vbe_core PUBLIC ${CMAKE_SOURCE_DIR}/include)
# MUMPS is called directly in symmetric mode (src/solvers/linear/mumps_solver.cc).
find_path(MUMPS_INCLUDE_DIR dmumps_c.h REQUIRED)
find_library(DMUMPS_LIBRARY dmumps REQUIRED)
# Debian's MUMPS has no METIS inside: vbe computes the ordering with it.
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
target_include_directories(vbe_core SYSTEM PUBLIC ${MUMPS_INCLUDE_DIR}
                                                  ${METIS_INCLUDE_DIR})
# Anasazi's LOBPCG certifies minima (src/solvers/linear/smallest_eigenpairs.cc);
# deal.II does not link it.
find_library(ANASAZI_LIBRARY trilinos_anasazi REQUIRED)
find_library(ANASAZI_EPETRA_LIBRARY trilinos_anasaziepetra REQUIRED)
# A geometry Mesh/File is meshed through the gmsh API (src/fem/gmsh_mesher.cc);
# deal.II links libgmsh too when built with it, vbe does not rely on that.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
target_include_directories(vbe_core SYSTEM PUBLIC ${GMSH_INCLUDE_DIR})
target_link_libraries(vbe_core Eigen3::Eigen ${DMUMPS_LIBRARY} ${METIS_LIBRARY}
                      ${ANASAZI_EPETRA_LIBRARY} ${ANASAZI_LIBRARY}
                      ${GMSH_LIBRARY})
# vbe compare and vbe sweep call scripts/plot_*.py from the source tree.
# (only those files, so that ccache hits for the rest across checkouts)
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/experiment/compare.cc
  ${CMAKE_SOURCE_DIR}/src/experiment/sweep.cc
  PROPERTIES COMPILE_DEFINITIONS VBE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_setup_target(vbe_core)

add_executable(vbe src/app/main.cc)
target_link_libraries(vbe vbe_core)
deal_ii_setup_target(vbe)

enable_testing()
add_subdirectory(tests)

# Micro-benchmark of the cell passes (bench/assembly/run.py); not a test.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(vbe_assembly_benchmark bench/assembly/assembly_benchmark.cc)
  target_link_libraries(vbe_assembly_benchmark vbe_core benchmark::benchmark)
  # Its cantilever is the unit tests' (tests/support/deformed_cantilever.h).
  target_include_directories(vbe_assembly_benchmark PRIVATE
                             ${CMAKE_SOURCE_DIR}/tests/support)
  deal_ii_setup_target(vbe_assembly_benchmark)
endif()

# The tangent's product, matrix-free against the sparse matrix
# (bench/matrix_free/run.py); not a test. Plain std::chrono timing.
add_executable(vbe_tangent_throughput bench/matrix_free/tangent_throughput.cc)
target_link_libraries(vbe_tangent_throughput vbe_core)
target_include_directories(vbe_tangent_throughput PRIVATE
                           ${CMAKE_SOURCE_DIR}/tests/support)
deal_ii_setup_target(vbe_tangent_throughput)

# The cost of contact between bodies per Newton iteration
# (bench/contact/surface_cost.py); not a test. Plain std::chrono timing.
add_executable(vbe_surface_contact_cost bench/contact/surface_contact_cost.cc)
target_link_libraries(vbe_surface_contact_cost vbe_core)
deal_ii_setup_target(vbe_surface_contact_cost)
