#pragma once

#include <vbe/energy/contact_forces.h>
#include <vbe/energy/contact_term.h>
#include <vbe/energy/dead_load_terms.h>
#include <vbe/energy/elastic_term.h>
#include <vbe/energy/friction_term.h>
#include <vbe/energy/gravity_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/energy/mass_operator.h>
#include <vbe/energy/surface_contact_term.h>
#include <vbe/energy/surface_friction_term.h>
#include <vbe/experiment/run.h>
#include <vbe/experiment/scene.h>
#include <vbe/fem/connected_bodies.h>
#include <vbe/fem/discretization.h>
#include <vbe/io/exact_error.h>
#include <vbe/io/probes.h>
#include <vbe/solvers/nonlinear/minimizer.h>

#include <mpi.h>

#include <map>
#include <memory>
#include <vector>

namespace vbe
{
  /**
   * @brief Everything a scene needs, built and checked before any output:
   * the discretization, the incremental potential E_n of the terms the
   * scene declares (and only those), the stored energies and the kinetic
   * energy that a run reports, the probes, the mass matrix and the common
   * convergence measure. Internal to `vbe run` and `vbe validate`
   * (src/experiment/run.cc); its constructor throws InputError.
   */
  template <int dim>
  struct Simulation
  {
    Simulation(const Scene &scene, MPI_Comm comm);

    /** The energies of the state (@p u, @p v) into @p row: elastic,
     * gravitational, load, barrier, kinetic, their total, min J, the
     * contact measures and the exact error if the scene gives one. */
    void
    measure(const VectorType &u, const VectorType &v, StepStatistics &row);

    /** The resultant contact forces on each body (ContactSurface::body):
     * from the other bodies through the surface term, and from the rigid
     * obstacles (empty without obstacles); and each body's momentum, M v
     * summed over its dofs (empty without inertia). Backward Euler makes
     * the change of a free body's momentum over a step dt times the sum of
     * these forces and its weight, to the solver's tolerance. */
    struct BodyForces
    {
      std::vector<dealii::Tensor<1, dim>> surface, friction, obstacles,
        momentum; // friction: between bodies, if the scene has it
    };

    /** The forces on each body at @p u and the momenta at @p v; with
     * contact between surfaces only. The surface forces are the same on
     * every rank, the others sums over the ranks (the same to round-off);
     * collective. */
    BodyForces
    body_forces(const VectorType &u, const VectorType &v) const;

    /** u at t = 0: Initial conditions/Displacement with the boundary
     * values (an owned vector). */
    VectorType
    initial_displacement() const;

    const Scene                           &scene;
    Discretization<dim>                    disc;
    IncrementalPotential<dim>              potential; // E_n
    IncrementalPotential<dim>              energies;  // W and gravity
    IncrementalPotential<dim>              kinetic;   // 1/2 v^T M v
    Probes<dim>                            probes;
    std::shared_ptr<ElasticTerm<dim>>      elastic;
    std::shared_ptr<InertiaTerm<dim>>      inertia;
    std::shared_ptr<GravityTerm<dim>>      gravity;
    /** Body force, traction, pressure: those the scene declares. */
    std::vector<std::shared_ptr<DeadLoadTerm<dim>>> dead_loads;
    std::shared_ptr<ContactTerm<dim>>      contact; // if obstacles
    std::shared_ptr<FrictionTerm<dim>>     friction; // if mu > 0
    /** Between bodies and within one, if the scene asks for it. */
    std::shared_ptr<SurfaceContactTerm<dim>> surface_contact;
    /** Friction between surfaces, if mu > 0 with surface contact. */
    std::shared_ptr<SurfaceFrictionTerm<dim>> surface_friction;
    /** The contact forces per node and per contact, if any contact. */
    std::unique_ptr<ContactForces<dim>>       contact_forces;

    /** With contact between surfaces: the mesh's bodies, and with
     * obstacles the body of each locally owned cell by active cell index. */
    ConnectedBodies<dim>                   bodies;
    std::vector<unsigned int>              body_of_cell;

    ConvergenceTest                        convergence;
    /** M of 1/2 v^T M v: the kinetic energy's matrix, assembled when
     * first asked for (matrix-free Newton never asks). */
    std::unique_ptr<MassOperator<dim>>     mass;
    /** The vector component of each owned dof, in the order of
     * disc.owned_dofs: sums M v into the momentum. */
    std::vector<unsigned char>             owned_component;
    std::unique_ptr<ExactSolutionError<dim>> exact_error; // if given

  private:
    /** A body that starts inside an obstacle: InputError. */
    void
    check_initial_contact() const;

    /** The body force, traction and pressure terms the scene declares. */
    void
    add_dead_loads();

    /** The barrier of the obstacles and, if mu > 0, the friction. */
    void
    add_contact();

    /** The barrier between surface primitives; InputError if the
     * surfaces start crossing or touching. */
    void
    add_surface_contact();

    /** bodies and body_of_cell. */
    void
    find_bodies();

    /** 1/2 v^T M v, its mass operator and the translations. */
    void
    build_kinetic_energy(
      const std::map<dealii::types::material_id, double> &densities);
  };
} // namespace vbe
