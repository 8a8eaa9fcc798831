# Scene tests: run the `vbe` executable on whole scenes and check its output
# with the Python checkers in this folder (standard library only). Each test
# works in its own folder ${CMAKE_CURRENT_BINARY_DIR}/<test name>, which the
# checker empties first, so the tests can run in parallel (ctest -j).

find_program(VBE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(VBE_PYTHON NAMES python3)
if(NOT VBE_PYTHON)
  message(WARNING "python3 not found: the scene tests are not added")
  return()
endif()

if(MPIEXEC_EXECUTABLE)
  set(VBE_MPIEXEC ${MPIEXEC_EXECUTABLE})
elseif(DEAL_II_MPIEXEC)
  set(VBE_MPIEXEC ${DEAL_II_MPIEXEC})
else()
  find_program(VBE_MPIEXEC NAMES mpirun mpiexec)
endif()

set(VBE_SCENES_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(VBE_DEFAULT_SCENE ${PROJECT_SOURCE_DIR}/parameters/default.prm)
# OpenMPI refuses to run as root (CI containers) unless told; the checkers
# also set these for the processes they start.
set(VBE_TEST_ENVIRONMENT
  OMPI_ALLOW_RUN_AS_ROOT=1
  OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  PYTHONDONTWRITEBYTECODE=1)

# vbe_scene_test(NAME name SCRIPT checker.py LABELS ... [TIMEOUT s]
#                [PROCESSORS n] ARGS ...)
function(vbe_scene_test)
  cmake_parse_arguments(T "" "NAME;SCRIPT;TIMEOUT;PROCESSORS" "LABELS;ARGS"
                        ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(NOT T_PROCESSORS)
    set(T_PROCESSORS 1)
  endif()
  add_test(NAME ${T_NAME}
    COMMAND ${VBE_PYTHON} -B ${VBE_SCENES_DIR}/${T_SCRIPT}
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

vbe_scene_test(NAME scene_default_short SCRIPT check_default_short.py
  LABELS scene
  ARGS --scene ${VBE_DEFAULT_SCENE})

vbe_scene_test(NAME scene_energy_decay SCRIPT check_energy_decay.py
  LABELS scene
  ARGS --scene ${VBE_SCENES_DIR}/energy_decay.prm)

if(VBE_MPIEXEC)
  vbe_scene_test(NAME mpi_default_two_ranks SCRIPT check_mpi_two_ranks.py
    LABELS mpi scene
    PROCESSORS 2
    ARGS --scene ${VBE_DEFAULT_SCENE} --mpiexec ${VBE_MPIEXEC})
else()
  message(WARNING "no mpirun/mpiexec found: mpi_default_two_ranks not added")
endif()

# One test per bad input, so that a failure names the case
# (check_bad_input.py --list prints the same names).
foreach(case
    bad_expression
    fe_degree_out_of_range
    gravity_wrong_length
    material_id_not_listed
    material_region_malformed
    override_without_value
    missing_mesh_file
    poisson_ratio_half
    probe_outside_mesh
    solver_not_in_selection
    time_step_negative
    time_step_zero
    unknown_boundary_id
    unknown_entry
    unknown_entry_override
    validate_bad
    validate_good)
  vbe_scene_test(NAME bad_input_${case} SCRIPT check_bad_input.py
    LABELS scene
    TIMEOUT 60
    ARGS --scene ${VBE_DEFAULT_SCENE} --case ${case})
endforeach()

# The probe search is collective under MPI (the lowest rank that owns a cell
# around the point evaluates it); a point outside the mesh must be rejected
# by every rank alike, without a hang.
if(VBE_MPIEXEC)
  vbe_scene_test(NAME bad_input_probe_outside_mesh_np2 SCRIPT check_bad_input.py
    LABELS mpi scene
    TIMEOUT 60
    PROCESSORS 2
    ARGS --scene ${VBE_DEFAULT_SCENE} --case probe_outside_mesh
         --mpiexec ${VBE_MPIEXEC})
endif()
