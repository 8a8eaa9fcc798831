# Scene tests: run the `vbe` executable on whole scenes and check its output
# with the Python checkers in this folder (standard library only). Each test
# works in its own folder ${CMAKE_CURRENT_BINARY_DIR}/<test name>, which the
# checker empties first, so the tests can run in parallel (ctest -j).

set(VBE_SCENES_DIR ${CMAKE_CURRENT_SOURCE_DIR})

vbe_python_test(NAME scene_default_short SCRIPT check_default_short.py
  LABELS scene
  ARGS --scene ${VBE_DEFAULT_SCENE})

vbe_python_test(NAME scene_minimal_2d SCRIPT check_minimal_2d.py
  LABELS scene)

# Every 2D/3D volume generator of deal.II: runs at two refinements or is
# refused in one line; known volumes converge (issue 27).
# Inexact Newton: the Eisenstat-Walker forcing, tied to the stopping test,
# costs no Newton iteration against near-exact solves (issue 28).
vbe_python_test(NAME scene_forcing_costs_no_newton_iteration
  SCRIPT check_forcing.py LABELS scene TIMEOUT 300
  ARGS --scene ${CMAKE_SOURCE_DIR}/bench/performance/cantilever.prm)
# Matrix-free Newton: the assembled Hessian's answer on 1, 2 and 3 ranks
# and the default scene's, within the stopping test (issue 28).
if(VBE_MPIEXEC)
  vbe_python_test(NAME scene_matrix_free_same_answers
    SCRIPT check_matrix_free.py LABELS scene mpi PROCESSORS 2 TIMEOUT 600
    ARGS --mpiexec ${VBE_MPIEXEC})
endif()
# Curved geometry: the ball's volume and Lame's thick sphere converge at
# the mapping's order (issue 27).
if(VBE_MPIEXEC)
  vbe_python_test(NAME scene_curved_geometry SCRIPT check_curved_geometry.py
    LABELS scene mpi PROCESSORS 2 TIMEOUT 900
    ARGS --scene ${VBE_SCENES_DIR}/lame_sphere.prm --mpiexec ${VBE_MPIEXEC})
else()
  vbe_python_test(NAME scene_curved_geometry SCRIPT check_curved_geometry.py
    LABELS scene TIMEOUT 900
    ARGS --scene ${VBE_SCENES_DIR}/lame_sphere.prm)
endif()
foreach(dimension 2 3)
  vbe_python_test(NAME scene_generators_${dimension}d SCRIPT check_generators.py
    LABELS scene TIMEOUT 900
    ARGS --scene ${VBE_SCENES_DIR}/generators.prm --dimension ${dimension})
  if(VBE_MPIEXEC)
    vbe_python_test(NAME scene_generators_${dimension}d_np2
      SCRIPT check_generators.py
      LABELS scene mpi PROCESSORS 2 TIMEOUT 900
      ARGS --scene ${VBE_SCENES_DIR}/generators.prm --dimension ${dimension}
           --ranks 2 --mpiexec ${VBE_MPIEXEC})
  endif()
endforeach()

# What a scene models on screen, its answer at the end, one rule for
# relative paths (issue 29).
if(VBE_MPIEXEC)
  vbe_python_test(NAME scene_report_lists_terms SCRIPT check_scene_report.py
    LABELS scene mpi
    PROCESSORS 2
    ARGS --mpiexec ${VBE_MPIEXEC})
else()
  vbe_python_test(NAME scene_report_lists_terms SCRIPT check_scene_report.py
    LABELS scene)
endif()
vbe_python_test(NAME scene_relative_paths SCRIPT check_relative_paths.py
  LABELS scene)

vbe_python_test(NAME scene_energy_decay SCRIPT check_energy_decay.py
  LABELS scene
  ARGS --scene ${VBE_SCENES_DIR}/energy_decay.prm)

# Second-order integrators (issue 26): a free linear body's energy is
# conserved over 1000 steps by the midpoint and Newmark; each integrator's
# order in dt; adaptive steps reject, land on output times, and follow the
# tolerance.
vbe_python_test(NAME scene_energy_conservation SCRIPT check_energy_conservation.py
  LABELS scene
  ARGS --scene ${VBE_SCENES_DIR}/energy_conservation.prm)
vbe_python_test(NAME scene_integrators_every_type SCRIPT check_integrator_scenes.py
  LABELS scene contact
  TIMEOUT 600
  ARGS --parameters ${CMAKE_SOURCE_DIR}/parameters)
foreach(mode orders adaptive)
  vbe_python_test(NAME scene_time_${mode} SCRIPT check_time_orders.py
    LABELS scene
    ARGS --scene ${VBE_SCENES_DIR}/time_order.prm --mode ${mode})
endforeach()

if(VBE_MPIEXEC)
  vbe_python_test(NAME mpi_default_two_ranks SCRIPT check_mpi_two_ranks.py
    LABELS mpi scene
    PROCESSORS 2
    ARGS --scene ${VBE_DEFAULT_SCENE} --mpiexec ${VBE_MPIEXEC})
  vbe_python_test(NAME mpi_default_three_ranks SCRIPT check_mpi_two_ranks.py
    LABELS mpi scene
    PROCESSORS 2
    ARGS --scene ${VBE_DEFAULT_SCENE} --mpiexec ${VBE_MPIEXEC} --ranks 3)
else()
  message(WARNING "no mpirun/mpiexec found: mpi_default_two_ranks not added")
endif()

# One test per bad input, so that a failure names the case
# (check_bad_input.py --list prints the same names).
foreach(case
    bad_expression
    body_force_bad_expression
    contact_bad_expression
    contact_bad_radius
    contact_starts_inside
    contact_unknown_boundary_id
    contact_unknown_obstacle
    contact_wrong_components
    contact_zero_normal
    fe_degree_out_of_range
    gmsh_entry_with_msh
    gmsh_geometry_lower_dimension
    gmsh_mesh_size_too_small
    gmsh_recombine_not_hexahedra
    gmsh_syntax_error
    gravity_wrong_length
    material_id_not_listed
    misspelled_entry
    misspelled_subsection
    material_region_malformed
    mesh_bodies_bad_shift
    mesh_bodies_touching
    mesh_bodies_with_file
    mesh_file_extension
    output_directory_unwritable
    override_without_value
    missing_geometry_file
    missing_mesh_file
    poisson_ratio_half
    pressure_wrong_components
    prism_mesh
    refinements_beyond_memory
    probe_outside_mesh
    rol_iteration_budget
    rol_step_not_in_selection
    rol_tolerance_override
    simplex_degree_3
    simplex_lumped_p2
    solver_not_in_selection
    time_step_negative
    time_step_zero
    traction_unknown_boundary_id
    traction_wrong_components
    unknown_boundary_id
    unknown_entry
    unknown_entry_override
    validate_bad
    validate_good)
  vbe_python_test(NAME bad_input_${case} SCRIPT check_bad_input.py
    LABELS scene
    TIMEOUT 60
    ARGS --scene ${VBE_DEFAULT_SCENE} --case ${case})
endforeach()

# The probe search is collective under MPI (the lowest rank that owns a cell
# around the point evaluates it); a point outside the mesh must be rejected
# by every rank alike, without a hang.
if(VBE_MPIEXEC)
  vbe_python_test(NAME bad_input_probe_outside_mesh_np2 SCRIPT check_bad_input.py
    LABELS mpi scene
    TIMEOUT 60
    PROCESSORS 2
    ARGS --scene ${VBE_DEFAULT_SCENE} --case probe_outside_mesh
         --mpiexec ${VBE_MPIEXEC})
  # gmsh meshes on rank 0 only: its error must reach every rank.
  vbe_python_test(NAME bad_input_gmsh_syntax_error_np2 SCRIPT check_bad_input.py
    LABELS mpi scene
    TIMEOUT 60
    PROCESSORS 2
    ARGS --scene ${VBE_DEFAULT_SCENE} --case gmsh_syntax_error
         --mpiexec ${VBE_MPIEXEC})
endif()

# Loads against closed-form answers; simplex meshes (issue 10).
vbe_python_test(NAME scene_loads_closed_form SCRIPT check_loads_closed_form.py
  LABELS scene)
vbe_python_test(NAME scene_simplex_gmsh SCRIPT check_simplex_scenes.py
  LABELS scene
  ARGS --part gmsh)
# A geometry Mesh/File meshed at run time by the gmsh API (issue 27): the
# mesh of gmsh's command line with the same options, Cook's membrane's
# shipped answer kept, one rank meshes under MPI, a gmsh crash is one line.
vbe_python_test(NAME scene_gmsh_same_as_cli SCRIPT check_gmsh_geometry.py
  LABELS scene
  TIMEOUT 300
  ARGS --part cli)
vbe_python_test(NAME scene_gmsh_cooks_membrane SCRIPT check_gmsh_geometry.py
  LABELS scene
  ARGS --part cooks)
vbe_python_test(NAME scene_gmsh_crash SCRIPT check_gmsh_geometry.py
  LABELS scene
  ARGS --part crash)
if(VBE_MPIEXEC)
  vbe_python_test(NAME mpi_gmsh_two_ranks SCRIPT check_gmsh_geometry.py
    LABELS mpi scene contact
    PROCESSORS 2
    ARGS --part mpi --mpiexec ${VBE_MPIEXEC})
endif()
vbe_python_test(NAME scene_simplex_cantilever SCRIPT check_simplex_scenes.py
  LABELS scene
  ARGS --part cantilever)
if(VBE_MPIEXEC)
  vbe_python_test(NAME mpi_simplex_two_ranks SCRIPT check_simplex_scenes.py
    LABELS mpi scene
    PROCESSORS 2
    ARGS --part mpi --mpiexec ${VBE_MPIEXEC})
  vbe_python_test(NAME mpi_simplex_three_ranks SCRIPT check_simplex_scenes.py
    LABELS mpi scene
    PROCESSORS 2
    ARGS --part mpi --mpiexec ${VBE_MPIEXEC} --ranks 3)
endif()

# Speed against error (issue 11): the sweep, a manufactured solution, the
# Newton iteration budget.
vbe_python_test(NAME scene_sweep_tiny SCRIPT check_sweep.py LABELS scene)
vbe_python_test(NAME scene_manufactured_solution SCRIPT check_manufactured.py
  LABELS scene)
vbe_python_test(NAME scene_iteration_budget SCRIPT check_iteration_budget.py
  LABELS scene
  ARGS --scene ${VBE_DEFAULT_SCENE})

# Robustness (issue 12): mutated scenes and meshes never crash vbe.
vbe_python_test(NAME fuzz_scene_files SCRIPT check_fuzz.py
  LABELS scene
  TIMEOUT 600
  ARGS --scene ${VBE_DEFAULT_SCENE} --count 60)
vbe_python_test(NAME output_disk_full SCRIPT check_output_failures.py
  LABELS scene)
if(VBE_MPIEXEC)
  vbe_python_test(NAME output_disk_full_np2 SCRIPT check_output_failures.py
    LABELS mpi scene
    PROCESSORS 2
    ARGS --mpiexec ${VBE_MPIEXEC})
endif()
vbe_python_test(NAME progress_line SCRIPT check_progress.py
  LABELS scene
  ARGS --scene ${VBE_DEFAULT_SCENE})
# Output/Format = xdmf against vtu, read by ParaView's XDMF reader.
vbe_python_test(NAME xdmf_output SCRIPT check_xdmf_output.py
  LABELS scene
  TIMEOUT 300
  ARGS --scene ${VBE_DEFAULT_SCENE} --parameters ${CMAKE_SOURCE_DIR}/parameters)
if(VBE_MPIEXEC)
  vbe_python_test(NAME xdmf_output_np2 SCRIPT check_xdmf_output.py
    LABELS mpi scene
    PROCESSORS 2
    TIMEOUT 300
    ARGS --scene ${VBE_DEFAULT_SCENE} --mpiexec ${VBE_MPIEXEC}
         --parameters ${CMAKE_SOURCE_DIR}/parameters)
endif()
vbe_python_test(NAME graceful_stop SCRIPT check_graceful_stop.py
  LABELS scene
  ARGS --scene ${VBE_DEFAULT_SCENE})
if(VBE_MPIEXEC)
  vbe_python_test(NAME graceful_stop_np2 SCRIPT check_graceful_stop.py
    LABELS mpi scene
    PROCESSORS 2
    ARGS --scene ${VBE_DEFAULT_SCENE} --mpiexec ${VBE_MPIEXEC})
endif()

# Checkpoint and restart (issue 12): SIGKILL at seeded random steps, resume,
# the uninterrupted answer to 1e-12; a refused resume changes nothing.
if(VBE_MPIEXEC)
  vbe_python_test(NAME resume_after_kill SCRIPT check_resume.py
    LABELS scene
    TIMEOUT 300
    ARGS --scene ${VBE_DEFAULT_SCENE} --errors --mpiexec ${VBE_MPIEXEC})
  vbe_python_test(NAME contact_bodies_resume_after_kill SCRIPT check_resume.py
    LABELS scene contact
    TIMEOUT 300
    ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_two_balls.prm
         --mpiexec ${VBE_MPIEXEC} --solver mumps --end-time 0.15
         --kill-steps 15,17,21 --name contact_bodies_resume_after_kill)
  # The integrators' history (x_{n-1}, v_{n-1}, a_n, the dt controller)
  # goes into checkpoints: a resume is the uninterrupted run's.
  vbe_python_test(NAME resume_after_kill_bdf2_adaptive SCRIPT check_resume.py
    LABELS scene
    TIMEOUT 300
    ARGS --scene ${VBE_DEFAULT_SCENE} --mpiexec ${VBE_MPIEXEC} --seed 7
         --set Time/Integrator=bdf2 --set Time/Adaptive=true
         --set "Time/Error tolerance=1e-3" --name resume_after_kill_bdf2_adaptive)
  vbe_python_test(NAME resume_after_kill_midpoint SCRIPT check_resume.py
    LABELS scene
    TIMEOUT 300
    ARGS --scene ${VBE_DEFAULT_SCENE} --mpiexec ${VBE_MPIEXEC} --seed 8
         --set Time/Integrator=implicit_midpoint --name resume_after_kill_midpoint)
  vbe_python_test(NAME resume_after_kill_newmark_np2 SCRIPT check_resume.py
    LABELS mpi scene
    PROCESSORS 2
    TIMEOUT 300
    ARGS --scene ${VBE_DEFAULT_SCENE} --mpiexec ${VBE_MPIEXEC} --ranks 2
         --seed 9 --set Time/Integrator=newmark --name resume_after_kill_newmark_np2)
  vbe_python_test(NAME resume_after_kill_amg_np2 SCRIPT check_resume.py
    LABELS mpi scene
    PROCESSORS 2
    TIMEOUT 300
    ARGS --scene ${VBE_DEFAULT_SCENE} --mpiexec ${VBE_MPIEXEC} --ranks 2
         --solver cg --seed 5)
endif()

# Contact (issue 13): a resting block carries its weight, impacts at large
# dt never penetrate, a homogeneous squeeze matches its closed form, a ball
# bounces with falling energy, KINSOL runs, a resume is exact, friction
# slides and sticks where Coulomb says.
foreach(case resting_block impact squeeze ball_drop kinsol resume friction)
  vbe_python_test(NAME contact_${case} SCRIPT check_contact.py
    LABELS scene contact
    TIMEOUT 300
    ARGS --parameters ${CMAKE_SOURCE_DIR}/parameters --case ${case})
endforeach()

# Contact output (issue 27): contact_forces.csv and the VTU fields
# contact_force, contact_pressure, friction_force. A resting cube carries
# its weight, pressure x lumped area = |force|; the block stack's pair rows
# obey Newton's third law and add up to body_forces.csv; Coulomb's bound on
# an incline; the field sums are the CSV's; a resume and 2 ranks give the
# same rows.
foreach(case resting_block block_stack friction resume)
  vbe_python_test(NAME contact_fields_${case} SCRIPT check_contact_fields.py
    LABELS scene contact
    ARGS --case ${case}
         --scene ${CMAKE_SOURCE_DIR}/parameters/contact_block_stack.prm)
endforeach()
if(VBE_MPIEXEC)
  vbe_python_test(NAME contact_fields_block_stack_np2
    SCRIPT check_contact_fields.py
    LABELS scene contact mpi
    PROCESSORS 2
    TIMEOUT 300
    ARGS --case block_stack_np2 --mpiexec ${VBE_MPIEXEC}
         --scene ${CMAKE_SOURCE_DIR}/parameters/contact_block_stack.prm)
endif()

# 10,000 steps: energy bounded, memory flat (bytes per step measured).
vbe_python_test(NAME long_run_stability SCRIPT check_long_run.py
  LABELS scene
  TIMEOUT 300
  ARGS --scene ${VBE_SCENES_DIR}/long_run.prm)

# The ROL backend (issue 14): trust region and line search give Newton's
# answer on the default scene (and on 2 ranks), converge where KINSOL
# linesearch fails (near incompressibility), refuse J <= 0 trial points, and
# replace an inverse that is not positive by the projected Hessian's.
foreach(case default_match near_incompressible feasibility indefinite)
  vbe_python_test(NAME rol_${case} SCRIPT check_rol.py
    LABELS scene solvers
    TIMEOUT 300
    ARGS --parameters ${CMAKE_SOURCE_DIR}/parameters
         --scene ${VBE_DEFAULT_SCENE} --case ${case})
endforeach()
if(VBE_MPIEXEC)
  vbe_python_test(NAME rol_two_ranks SCRIPT check_rol.py
    LABELS mpi scene solvers
    PROCESSORS 2
    TIMEOUT 300
    ARGS --parameters ${CMAKE_SOURCE_DIR}/parameters
         --scene ${VBE_DEFAULT_SCENE} --case two_ranks --mpiexec ${VBE_MPIEXEC})
endif()

# Contact between bodies (issue 24): momentum, energy, no intersection by
# CGAL's independent test, the same answer on 2 ranks.
vbe_python_test(NAME contact_bodies_two_balls SCRIPT check_contact_bodies.py
  LABELS scene contact
  TIMEOUT 300
  ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_two_balls.prm
       --case two_balls
       --surface-check $<TARGET_FILE:check_surface_intersections>)
# The stack of three blocks on a floor and the stiff ball on a soft plate
# (issue 24): each free body's momentum against its contact resultants in
# body_forces.csv at every step, the weights carried at rest, CGAL on every
# step's surface, energy.
foreach(case block_stack stiff_ball friction_ramp)
  vbe_python_test(NAME contact_bodies_${case} SCRIPT check_contact_bodies.py
    LABELS scene contact
    TIMEOUT 300
    ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_${case}.prm
         --case ${case}
         --surface-check $<TARGET_FILE:check_surface_intersections>)
endforeach()
# Self contact (issue 24): the mat twisted until it folds onto itself
# (10 x 10 x 2 cells instead of 20 x 20 x 2, every surface written) and the
# rod twisted until it loops (25 cells instead of 50, dt doubled, to 5 s):
# touching, positive distances, CGAL clean, the oracle sees a fold-through.
vbe_python_test(NAME contact_bodies_mat_twist SCRIPT check_contact_bodies.py
  LABELS scene contact
  TIMEOUT 300
  ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_mat_twist.prm
       --case mat_twist
       "--set=Mesh/Generator arguments=10, 10, 2 : -0.5, -0.5, -0.01 : 0.5, 0.5, 0.01 : true"
       --set=Output/Interval=1
       --surface-check $<TARGET_FILE:check_surface_intersections>)
vbe_python_test(NAME contact_bodies_rod_twist SCRIPT check_contact_bodies.py
  LABELS scene contact
  TIMEOUT 300
  ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_rod_twist.prm
       --case rod_twist
       "--set=Mesh/Generator arguments=25, 2, 2 : 0, -0.01, -0.01 : 1, 0.01, 0.01 : true"
       "--set=Time/Time step=0.02" "--set=Time/End time=5"
       --set=Output/Interval=2
       --surface-check $<TARGET_FILE:check_surface_intersections>)
# The second-order integrators in contact (issue 26), CGAL on every step:
# Newmark folds the mat faster than backward Euler (its rotated edge would
# cross the fold without the CCD of the boundary motion); the midpoint's
# extrapolated end states on the two balls.
vbe_python_test(NAME contact_bodies_mat_twist_newmark SCRIPT check_contact_bodies.py
  LABELS scene contact
  TIMEOUT 300
  ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_mat_twist.prm
       --case mat_twist
       "--set=Mesh/Generator arguments=10, 10, 2 : -0.5, -0.5, -0.01 : 0.5, 0.5, 0.01 : true"
       --set=Output/Interval=1 --set=Time/Integrator=newmark
       --surface-check $<TARGET_FILE:check_surface_intersections>)
vbe_python_test(NAME contact_bodies_two_balls_midpoint SCRIPT check_contact_bodies.py
  LABELS scene contact
  TIMEOUT 300
  ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_two_balls.prm
       --case two_balls --set=Time/Integrator=implicit_midpoint
       --surface-check $<TARGET_FILE:check_surface_intersections>)
vbe_python_test(NAME contact_bodies_two_balls_backends
  SCRIPT check_contact_bodies.py
  LABELS scene contact
  TIMEOUT 300
  ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_two_balls.prm
       --case two_balls_backends
       --surface-check $<TARGET_FILE:check_surface_intersections>)
if(VBE_MPIEXEC)
  # The stack and the stiff ball on 2 ranks (3 ranks: the two balls; 3
  # oversubscribed ranks take the stack 60-100 s).
  foreach(scene block_stack stiff_ball friction_ramp)
    vbe_python_test(NAME contact_bodies_${scene}_np2
      SCRIPT check_contact_bodies.py
      LABELS scene contact mpi
      PROCESSORS 2
      TIMEOUT 300
      ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_${scene}.prm
           --case ${scene}_np2 --mpiexec ${VBE_MPIEXEC}
           --surface-check $<TARGET_FILE:check_surface_intersections>)
  endforeach()
  # The twisted mat (2 and 3 ranks) and rod (2 ranks) at their ctest
  # sizes: they buckle from their scenes' seed velocity, not from
  # round-off, so the ranks agree through the buckling and the folds
  # (doc/contact.md, "On several ranks").
  foreach(ranks 2 3)
    vbe_python_test(NAME contact_bodies_mat_twist_np${ranks}
      SCRIPT check_contact_bodies.py
      LABELS scene contact mpi
      PROCESSORS 2
      TIMEOUT 400
      ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_mat_twist.prm
           --case mat_twist_np${ranks} --mpiexec ${VBE_MPIEXEC}
           "--set=Mesh/Generator arguments=10, 10, 2 : -0.5, -0.5, -0.01 : 0.5, 0.5, 0.01 : true"
           --set=Output/Interval=8
           --surface-check $<TARGET_FILE:check_surface_intersections>)
  endforeach()
  vbe_python_test(NAME contact_bodies_rod_twist_np2
    SCRIPT check_contact_bodies.py
    LABELS scene contact mpi
    PROCESSORS 2
    TIMEOUT 400
    ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_rod_twist.prm
         --case rod_twist_np2 --mpiexec ${VBE_MPIEXEC}
         "--set=Mesh/Generator arguments=25, 2, 2 : 0, -0.01, -0.01 : 1, 0.01, 0.01 : true"
         "--set=Time/Time step=0.02" "--set=Time/End time=5"
         --set=Output/Interval=10
         --surface-check $<TARGET_FILE:check_surface_intersections>)
  foreach(ranks 2 3)
    vbe_python_test(NAME contact_bodies_two_balls_np${ranks}
      SCRIPT check_contact_bodies.py
      LABELS scene contact mpi
      PROCESSORS 2
      TIMEOUT 300
      ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_two_balls.prm
           --case two_balls_np${ranks} --mpiexec ${VBE_MPIEXEC}
           --surface-check $<TARGET_FILE:check_surface_intersections>)

  endforeach()
endif()

# Friction between bodies (issue 24): a block sliding to rest on a clamped
# slab decelerates at backward Euler's mu g and stops where it says (2D and
# 3D); on a 30 degree incline it slides with g (sin - mu cos) or sticks; a
# resume mid-slide is exact; 1, 2 and 3 ranks agree.
foreach(case slide incline resume slide_3d)
  vbe_python_test(NAME contact_bodies_friction_${case}
    SCRIPT check_contact_bodies_friction.py
    LABELS scene contact
    TIMEOUT 120
    ARGS --case ${case})
endforeach()
if(VBE_MPIEXEC)
  vbe_python_test(NAME contact_bodies_friction_ranks
    SCRIPT check_contact_bodies_friction.py
    LABELS scene contact mpi
    PROCESSORS 2
    TIMEOUT 120
    ARGS --case ranks --mpiexec ${VBE_MPIEXEC})
endif()

# Certified minima (issue 25): the perfect column stays straight past its
# critical load without escape (each saddle flagged, inertia and LOBPCG
# agreeing) and buckles at the FE critical load with it; Cook's slab ends
# at one minimum with CG + AMG, KLU and MUMPS.
vbe_python_test(NAME stability_euler SCRIPT check_stability.py
  LABELS scene
  TIMEOUT 300
  ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/euler_buckling.prm --case euler)
vbe_python_test(NAME stability_arch SCRIPT check_stability.py
  LABELS scene
  TIMEOUT 300
  ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/shallow_arch.prm --case arch)
vbe_python_test(NAME stability_balanced_disc SCRIPT check_stability.py
  LABELS scene
  TIMEOUT 300
  ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/contact_impact.prm --case vertex)
vbe_python_test(NAME stability_cooks_slab SCRIPT check_stability.py
  LABELS scene
  TIMEOUT 300
  ARGS --scene ${CMAKE_SOURCE_DIR}/parameters/cooks_membrane_slab.prm
       --case cooks_slab)
