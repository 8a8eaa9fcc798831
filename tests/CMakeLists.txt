find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: one executable, every tests/unit/*.cc, with an MPI-aware main.
file(GLOB VBE_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cc)
add_executable(vbe_unit_tests ${VBE_UNIT_SOURCES})
# CGAL (header-only, with GMP and MPFR for its exact predicates) is the
# independent oracle of the contact tests: tests/support/cgal_surface_check.h.
target_link_libraries(vbe_unit_tests vbe_core GTest::gtest gmp mpfr)
# Fixtures shared with the benchmarks (box_scene.h, deformed_cantilever.h).
target_include_directories(vbe_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
deal_ii_setup_target(vbe_unit_tests)
# The CGAL oracle for the contact surfaces a scene writes (tests/tools).
add_executable(check_surface_intersections tools/check_surface_intersections.cc)
target_link_libraries(check_surface_intersections vbe_core gmp mpfr)
target_include_directories(check_surface_intersections PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/support)
deal_ii_setup_target(check_surface_intersections)
gtest_discover_tests(vbe_unit_tests
  PROPERTIES LABELS unit
  DISCOVERY_TIMEOUT 60)

# Scene tests (scenes/, solvers/, hard/) run the `vbe` executable through
# Python checkers (Debian's /usr/bin/python3, standard library only); each
# works in its own folder <build>/tests/<dir>/<test name>, which the checker
# empties first, so they can run in parallel (ctest -j).
find_program(VBE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(VBE_PYTHON NAMES python3)
if(MPIEXEC_EXECUTABLE)
  set(VBE_MPIEXEC ${MPIEXEC_EXECUTABLE})
elseif(DEAL_II_MPIEXEC)
  set(VBE_MPIEXEC ${DEAL_II_MPIEXEC})
else()
  find_program(VBE_MPIEXEC NAMES mpirun mpiexec)
endif()
set(VBE_DEFAULT_SCENE ${PROJECT_SOURCE_DIR}/parameters/default.prm)
# OpenMPI refuses to run as root (CI containers) unless told; the checkers
# also set these for the processes they start.
set(VBE_TEST_ENVIRONMENT
  OMPI_ALLOW_RUN_AS_ROOT=1
  OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  PYTHONDONTWRITEBYTECODE=1)

# The MUMPS interface with its rows split over two ranks.
if(VBE_MPIEXEC)
  add_test(NAME unit_mumps_solver_np2
    COMMAND ${VBE_MPIEXEC} -np 2 $<TARGET_FILE:vbe_unit_tests>
            --gtest_filter=MumpsSolver.*)
  set_tests_properties(unit_mumps_solver_np2 PROPERTIES
    LABELS unit PROCESSORS 2 TIMEOUT 60
    ENVIRONMENT "${VBE_TEST_ENVIRONMENT}")
  # The matrix-free Hessian, its multigrid, the matrix-free mass and energy with
  # the cells on two ranks.
  add_test(NAME unit_matrix_free_np2
    COMMAND ${VBE_MPIEXEC} -np 2 $<TARGET_FILE:vbe_unit_tests>
            --gtest_filter=MatrixFreeHessian.*:MatrixFreeMultigrid.*:MassOperator.*:MatrixFreeEnergy.*)
  set_tests_properties(unit_matrix_free_np2 PROPERTIES
    LABELS "unit;mpi" PROCESSORS 2 TIMEOUT 60
    ENVIRONMENT "${VBE_TEST_ENVIRONMENT}")
  # The vectors' shared maps with ghosts from the other rank.
  add_test(NAME unit_vector_layout_np2
    COMMAND ${VBE_MPIEXEC} -np 2 $<TARGET_FILE:vbe_unit_tests>
            --gtest_filter=Discretization.VectorsShareOneMapEach)
  set_tests_properties(unit_vector_layout_np2 PROPERTIES
    LABELS "unit;mpi" PROCESSORS 2 TIMEOUT 60
    ENVIRONMENT "${VBE_TEST_ENVIRONMENT}")
  # The contact surface gathered from cells on two ranks, and the contact
  # and friction terms between its primitives evaluated on them.
  add_test(NAME unit_contact_surface_np2
    COMMAND ${VBE_MPIEXEC} -np 2 $<TARGET_FILE:vbe_unit_tests>
            --gtest_filter=ContactSurface.*:SurfaceContactTerm.*:ContactPotential.*:ConnectedBodies.*:SurfaceFrictionTerm.*)
  set_tests_properties(unit_contact_surface_np2 PROPERTIES
    LABELS "unit;mpi" PROCESSORS 2 TIMEOUT 60
    ENVIRONMENT "${VBE_TEST_ENVIRONMENT}")
endif()

# vbe_python_test(NAME name SCRIPT checker.py LABELS ... [TIMEOUT s]
#                 [PROCESSORS n] ARGS ...): the checker in the calling
# folder, with --vbe and --work-dir given.
function(vbe_python_test)
  cmake_parse_arguments(T "" "NAME;SCRIPT;TIMEOUT;PROCESSORS" "LABELS;ARGS"
                        ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(NOT T_PROCESSORS)
    set(T_PROCESSORS 1)
  endif()
  add_test(NAME ${T_NAME}
    COMMAND ${VBE_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/${T_SCRIPT}
            --vbe $<TARGET_FILE:vbe>
            --work-dir ${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}
            ${T_ARGS}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${T_NAME} PROPERTIES
    LABELS "${T_LABELS}"
    TIMEOUT ${T_TIMEOUT}
    PROCESSORS ${T_PROCESSORS}
    ENVIRONMENT "${VBE_TEST_ENVIRONMENT}")
endfunction()

if(VBE_PYTHON)
  add_subdirectory(scenes)
  add_subdirectory(solvers)
  add_subdirectory(hard)
else()
  message(WARNING "python3 not found: the scene tests are not added")
endif()

# The layers and sizes that doc/design.md promises (tests/structure).
add_test(NAME structure_layers_and_sizes
  COMMAND ${VBE_PYTHON} -B ${CMAKE_CURRENT_SOURCE_DIR}/structure/check_structure.py
          --root ${PROJECT_SOURCE_DIR})
set_tests_properties(structure_layers_and_sizes PROPERTIES LABELS structure)

# The parameter reference in doc/ is generated from the code: it must match.
add_test(NAME doc_parameter_reference_up_to_date
  COMMAND sh -c "'$<TARGET_FILE:vbe>' parameters --markdown | diff -u '${PROJECT_SOURCE_DIR}/doc/parameters.md' - > /dev/null || { echo 'doc/parameters.md is stale: run build/vbe parameters --markdown > doc/parameters.md'; exit 1; }")
set_tests_properties(doc_parameter_reference_up_to_date PROPERTIES LABELS unit)
