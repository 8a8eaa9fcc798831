# Solver tests: run the `vbe` executable on small scenes (the default
# cantilever on a coarse 8 x 1 x 1 Q2 mesh, tests/solvers/compressed_bar.prm)
# and check materials, Hessian projections, linear solvers, KINSOL, MPI and
# `vbe compare` with the Python checkers in this folder (standard library
# only; they import tests/scenes/scene_common.py). Each test works in its own
# folder ${CMAKE_CURRENT_BINARY_DIR}/<test name>, which the checker empties
# first, so the tests can run in parallel (ctest -j).

find_program(VBE_SOLVERS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(VBE_SOLVERS_PYTHON NAMES python3)
if(NOT VBE_SOLVERS_PYTHON)
  message(WARNING "python3 not found: the solver tests are not added")
  return()
endif()

if(MPIEXEC_EXECUTABLE)
  set(VBE_SOLVERS_MPIEXEC ${MPIEXEC_EXECUTABLE})
elseif(DEAL_II_MPIEXEC)
  set(VBE_SOLVERS_MPIEXEC ${DEAL_II_MPIEXEC})
else()
  find_program(VBE_SOLVERS_MPIEXEC NAMES mpirun mpiexec)
endif()

set(VBE_SOLVERS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(VBE_SOLVERS_DEFAULT_SCENE ${PROJECT_SOURCE_DIR}/parameters/default.prm)
set(VBE_SOLVERS_BAR_SCENE ${CMAKE_CURRENT_SOURCE_DIR}/compressed_bar.prm)
# OpenMPI refuses to run as root (CI containers) unless told; the checkers
# also set these for the processes they start.
set(VBE_SOLVERS_ENVIRONMENT
  OMPI_ALLOW_RUN_AS_ROOT=1
  OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  PYTHONDONTWRITEBYTECODE=1)

# vbe_solver_test(NAME name SCRIPT checker.py LABELS ... [TIMEOUT s]
#                 [PROCESSORS n] ARGS ...)
function(vbe_solver_test)
  cmake_parse_arguments(T "" "NAME;SCRIPT;TIMEOUT;PROCESSORS" "LABELS;ARGS"
                        ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(NOT T_PROCESSORS)
    set(T_PROCESSORS 1)
  endif()
  add_test(NAME ${T_NAME}
    COMMAND ${VBE_SOLVERS_PYTHON} -B ${VBE_SOLVERS_DIR}/${T_SCRIPT}
            --vbe $<TARGET_FILE:vbe>
            --work-dir ${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}
            ${T_ARGS}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${T_NAME} PROPERTIES
    LABELS "${T_LABELS}"
    TIMEOUT ${T_TIMEOUT}
    PROCESSORS ${T_PROCESSORS}
    ENVIRONMENT "${VBE_SOLVERS_ENVIRONMENT}")
endfunction()

vbe_solver_test(NAME material_every_model_runs
  SCRIPT check_material_every_model.py
  LABELS scene
  ARGS --scene ${VBE_SOLVERS_DEFAULT_SCENE})

vbe_solver_test(NAME material_small_load_agreement
  SCRIPT check_material_small_load.py
  LABELS scene
  ARGS --scene ${VBE_SOLVERS_DEFAULT_SCENE})

vbe_solver_test(NAME projection_compressed_bar
  SCRIPT check_projection_compressed_bar.py
  LABELS scene
  ARGS --scene ${VBE_SOLVERS_BAR_SCENE})

vbe_solver_test(NAME newton_converges_near_rest
  SCRIPT check_newton_near_rest.py
  LABELS scene
  ARGS --scene ${VBE_SOLVERS_BAR_SCENE})

vbe_solver_test(NAME linear_solvers_same_state
  SCRIPT check_linear_solvers.py
  LABELS scene
  ARGS --scene ${VBE_SOLVERS_DEFAULT_SCENE})

vbe_solver_test(NAME newton_monotone_energy
  SCRIPT check_newton_monotone.py
  LABELS scene
  ARGS --scene ${VBE_SOLVERS_DEFAULT_SCENE} --bar ${VBE_SOLVERS_BAR_SCENE})

if(VBE_SOLVERS_MPIEXEC)
  vbe_solver_test(NAME mpi_iterative_two_ranks
    SCRIPT check_mpi_iterative.py
    LABELS mpi scene
    PROCESSORS 2
    ARGS --scene ${VBE_SOLVERS_DEFAULT_SCENE}
         --mpiexec ${VBE_SOLVERS_MPIEXEC})
else()
  message(WARNING "no mpirun/mpiexec found: mpi_iterative_two_ranks not added")
endif()

vbe_solver_test(NAME kinsol_matches_newton
  SCRIPT check_kinsol.py
  LABELS scene
  ARGS --scene ${VBE_SOLVERS_DEFAULT_SCENE})

vbe_solver_test(NAME compare_tiny_scene
  SCRIPT check_compare_tiny.py
  LABELS scene
  ARGS --scene ${VBE_SOLVERS_DEFAULT_SCENE})
