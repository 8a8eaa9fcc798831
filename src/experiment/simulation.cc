#include <vbe/base/input_error.h>
#include <vbe/energy/surface_crossing.h>
#include <vbe/experiment/simulation.h>
#include <vbe/material/material_registry.h>

#include <algorithm>
#include <array>
#include <map>
#include <string>

namespace vbe
{
  namespace
  {
    // The largest Young's modulus: what kappa = auto scales with.
    double
    stiffest_modulus(const Scene &scene)
    {
      double stiffest = 0.0;
      for (const auto &m : scene.materials)
        stiffest = std::max(stiffest, m.constants.youngs_modulus);
      return stiffest;
    }
  } // namespace

  template <int dim>
  Simulation<dim>::Simulation(const Scene &scene, MPI_Comm comm)
    : scene(scene)
    , disc(discretization_settings(scene), comm)
    , potential(disc)
    , energies(disc)
    , kinetic(disc)
    , probes(disc, scene.output.probe_points, scene.file)
  {
    // deal.II 9.4's HDF5 output crashes on subdivided simplex patches.
    if (scene.output.format == "xdmf" && disc.is_simplex() &&
        disc.fe.degree > 1)
      throw InputError(scene.file, "Output/Format",
                       "xdmf writes simplex meshes of degree 1 only (deal.II "
                       "9.4); use vtu for degree " +
                         std::to_string(disc.fe.degree));
    std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
                                                 models;
    std::map<dealii::types::material_id, double> densities;
    for (const auto &m : scene.materials)
      {
        models[m.id]    = create_material<dim>(m.model, m.constants);
        densities[m.id] = m.constants.density;
      }
    elastic = std::make_shared<ElasticTerm<dim>>(models);

    // Model only what the scene needs: each term only if it is there.
    potential.add_term(elastic);
    energies.add_term(elastic);
    if (!scene.time.quasi_static)
      {
        inertia = std::make_shared<InertiaTerm<dim>>(
          disc, densities, scene.discretization.lumped_mass);
        potential.add_term(inertia);
      }
    if (scene.loads.has_gravity())
      {
        dealii::Tensor<1, dim> g;
        for (unsigned int d = 0; d < dim; ++d)
          g[d] = scene.loads.gravity[d];
        gravity = std::make_shared<GravityTerm<dim>>(g, densities);
        potential.add_term(gravity);
        energies.add_term(gravity);
      }
    add_dead_loads();
    if (scene.contact.has_obstacles())
      add_contact();
    if (scene.contact.between_surfaces())
      add_surface_contact();
    if (contact || surface_contact)
      contact_forces = std::make_unique<ContactForces<dim>>(
        disc, scene.contact.boundary_ids, contact.get(), friction.get(),
        surface_contact.get(), surface_friction.get());
    build_kinetic_energy(densities);

    convergence.test               = scene.nonlinear.convergence_test;
    convergence.tolerance          = scene.nonlinear.tolerance;
    convergence.absolute_tolerance = scene.nonlinear.absolute_tolerance;
    convergence.length_scale       = disc.body_size();
    if (!scene.output.exact_displacement.empty())
      exact_error = std::make_unique<ExactSolutionError<dim>>(
        disc, scene.output.exact_displacement);
  }

  template <int dim>
  VectorType
  Simulation<dim>::initial_displacement() const
  {
    VectorType u0;
    disc.reinit_vector(u0);
    disc.interpolate(scene.initial.displacement, u0);
    disc.apply_boundary_values(0.0, u0);
    return u0;
  }

  // A body that starts inside an obstacle has no feasible state to
  // start from: bad input, found before anything is written.
  template <int dim>
  void
  Simulation<dim>::check_initial_contact() const
  {
    const VectorType u0 = initial_displacement();
    const ContactMeasure m = contact->measure(u0);
    if (m.n_nodes == 0)
      throw InputError(scene.file, "Contact/Boundary ids",
                       "no boundary face of the body has these ids");
    if (!(m.min_distance > 0))
      throw InputError(scene.file, "Contact/Obstacles",
                       "the body starts inside an obstacle (a surface node "
                       "is " + std::to_string(-m.min_distance) +
                         " m inside or on it at t = 0)");
  }

  template <int dim>
  void
  Simulation<dim>::add_dead_loads()
  {
    const auto &loads     = scene.loads;
    const bool  with_time = loads.time_dependent();
    if (loads.has_body_force())
      dead_loads.push_back(std::make_shared<BodyForceTerm<dim>>(
        disc, loads.body_force, with_time));
    using Kind = typename SurfaceLoadTerm<dim>::Kind;
    if (!loads.traction.boundary_ids.empty())
      dead_loads.push_back(std::make_shared<SurfaceLoadTerm<dim>>(
        disc, Kind::traction, loads.traction.boundary_ids,
        loads.traction.expressions, with_time));
    if (!loads.pressure.boundary_ids.empty())
      dead_loads.push_back(std::make_shared<SurfaceLoadTerm<dim>>(
        disc, Kind::pressure, loads.pressure.boundary_ids,
        loads.pressure.expressions, with_time));
    for (const auto &load : dead_loads)
      {
        potential.add_term(load);
        energies.add_term(load);
      }
  }

  template <int dim>
  void
  Simulation<dim>::add_contact()
  {
    const double stiffest = stiffest_modulus(scene);
    contact =
      std::make_shared<ContactTerm<dim>>(disc, scene.contact, stiffest);
    check_initial_contact();
    potential.add_term(contact);
    energies.add_term(contact);
    if (scene.contact.friction_coefficient > 0)
      {
        // Dissipation: in E_n, not among the stored energies.
        friction = std::make_shared<FrictionTerm<dim>>(
          disc, contact, scene.contact.friction_coefficient,
          scene.contact.friction_velocity);
        potential.add_term(friction);
      }
  }

  template <int dim>
  void
  Simulation<dim>::add_surface_contact()
  {
    const double stiffest = stiffest_modulus(scene);
    const auto &c   = scene.contact;
    surface_contact = std::make_shared<SurfaceContactTerm<dim>>(
      disc, c, stiffest, c.self_contact);
    const auto &surface = surface_contact->surface();
    if (surface.faces.empty())
      throw InputError(scene.file, "Contact/Boundary ids",
                       "no boundary face of the mesh has these ids");
    if (!c.self_contact && surface.n_components < 2)
      throw InputError(scene.file, "Contact/Between bodies",
                       "the contact surface is one connected piece, so "
                       "there are no other bodies to touch; set Self "
                       "contact = true for a body touching itself");

    // The initial state: no crossing and no contact (the barrier is
    // infinite there).
    const VectorType u0 = initial_displacement();
    const auto x = surface_contact->positions(u0);
    if (const auto crossing = find_surface_crossing(surface, x, c.self_contact))
      throw InputError(scene.file, "Mesh",
                       "the bodies intersect at t = 0: " + *crossing);
    const double d = surface_contact->min_distance(u0);
    if (d >= 0 && !(d > 0))
      throw InputError(scene.file, "Mesh",
                       "the surfaces touch at t = 0 (a distance of 0 "
                       "between primitives)");
    // Newton asks for the feasible step; the other backends only see
    // that an evaluation is infeasible.
    if (scene.nonlinear.backend != "newton")
      surface_contact->guard_evaluations(u0);
    potential.add_global_term(surface_contact);
    energies.add_global_term(surface_contact);
    if (c.friction_coefficient > 0)
      {
        // Dissipation: in E_n, not among the stored energies.
        surface_friction = std::make_shared<SurfaceFrictionTerm<dim>>(
          surface_contact, c.friction_coefficient, c.friction_velocity);
        potential.add_global_term(surface_friction);
      }
    find_bodies();
  }

  // Each cell's body from its first dof's (all its dofs are in one body),
  // through a ghosted vector of the owned dofs' bodies.
  template <int dim>
  void
  Simulation<dim>::find_bodies()
  {
    bodies = find_connected_bodies(disc.dof_handler);
    if (!contact)
      return;
    VectorType owned;
    disc.reinit_vector(owned);
    for (const auto dof : bodies.owned_dofs)
      owned[dof] = bodies.body_of(dof);
    owned.compress(dealii::VectorOperation::insert);
    VectorType labels;
    disc.reinit_ghosted_vector(labels);
    labels = owned;
    body_of_cell.assign(disc.triangulation.n_active_cells(), 0);
    std::vector<dealii::types::global_dof_index> dofs(disc.fe.n_dofs_per_cell());
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(dofs);
          body_of_cell[cell->active_cell_index()] =
            static_cast<unsigned int>(labels[dofs[0]]);
        }
  }

  template <int dim>
  typename Simulation<dim>::BodyForces
  Simulation<dim>::body_forces(const VectorType &u, const VectorType &v) const
  {
    BodyForces f;
    f.surface = surface_contact->body_forces(u);
    if (surface_friction)
      f.friction = surface_friction->body_forces(u);
    if (contact)
      f.obstacles = contact->body_forces(u, body_of_cell, bodies.n_bodies);
    if (inertia)
      {
        VectorType Mv;
        disc.reinit_vector(Mv);
        mass->vmult(Mv, v);
        std::vector<double> p(bodies.n_bodies * dim, 0.0);
        std::size_t         n = 0;
        for (const auto dof : bodies.owned_dofs)
          {
            p[bodies.body_of_owned_dof[n] * dim +
              owned_component[disc.owned_dofs.index_within_set(dof)]] += Mv[dof];
            ++n;
          }
        dealii::Utilities::MPI::sum(p, disc.communicator(), p);
        f.momentum.resize(bodies.n_bodies);
        for (unsigned int b = 0; b < bodies.n_bodies; ++b)
          for (unsigned int d = 0; d < dim; ++d)
            f.momentum[b][d] = p[b * dim + d];
      }
    return f;
  }

  template <int dim>
  void
  Simulation<dim>::build_kinetic_energy(
    const std::map<dealii::types::material_id, double> &densities)
  {
    // 1/2 v^T M v is the inertia term with dt = 1 and chi = 0.
    auto kinetic_term = std::make_shared<InertiaTerm<dim>>(
      disc, densities, scene.discretization.lumped_mass);
    VectorType zero;
    disc.reinit_vector(zero);
    kinetic_term->set_step(1.0, zero);
    kinetic.add_term(kinetic_term);

    // The condensed mass matrix (for momenta, the initial acceleration and
    // Newton's H + w M fallback): the Hessian of 1/2 v^T M v.
    mass = std::make_unique<MassOperator<dim>>(kinetic);
    owned_component.assign(disc.owned_dofs.n_elements(), 0);
    std::vector<dealii::types::global_dof_index> dofs(disc.fe.n_dofs_per_cell());
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < dofs.size(); ++i)
            if (disc.owned_dofs.is_element(dofs[i]))
              owned_component[disc.owned_dofs.index_within_set(dofs[i])] =
                disc.dof_component[i];
        }
  }

  template <int dim>
  void
  Simulation<dim>::measure(const VectorType &u,
                           const VectorType &v,
                           StepStatistics   &row)
  {
    const PotentialValue e = energies.evaluate(u, EvaluationLevel::value);
    // energies holds elastic, [gravity], the dead loads, [barrier], then
    // the global [surface barrier].
    const std::size_t n_terms =
      e.term_values.size() - (contact ? 1 : 0) - (surface_contact ? 1 : 0);
    row.elastic_energy       = e.term_values[0];
    row.gravitational_energy = gravity ? e.term_values[1] : 0.0;
    row.load_energy          = 0.0;
    for (std::size_t t = gravity ? 2 : 1; t < n_terms; ++t)
      row.load_energy += e.term_values[t];
    if (contact)
      {
        row.barrier_energy      = e.term_values[n_terms];
        const ContactMeasure cm = contact->measure(u);
        row.min_obstacle_distance = cm.min_distance;
        row.contact_force         = cm.force;
      }
    if (surface_contact)
      {
        row.barrier_energy += e.term_values.back();
        row.min_surface_distance = surface_contact->min_distance(u);
      }
    for (const double d : {row.min_obstacle_distance, row.min_surface_distance})
      if (d >= 0 && (row.min_distance < 0 || d < row.min_distance))
        row.min_distance = d;
    row.kinetic_energy =
      inertia ? kinetic.evaluate(v, EvaluationLevel::value).value : 0.0;
    if (inertia)
      {
        // M v, then its sum per component: the translations are the
        // first dim rigid-body modes of each body.
        VectorType Mv;
        disc.reinit_vector(Mv);
        mass->vmult(Mv, v);
        std::array<double, dim> p{};
        std::size_t             k = 0;
        for (const auto dof : disc.owned_dofs)
          p[owned_component[k++]] += Mv[dof];
        for (unsigned int d = 0; d < dim; ++d)
          row.momentum[d] = dealii::Utilities::MPI::sum(p[d], disc.communicator());
      }
    row.total_energy = row.elastic_energy + row.gravitational_energy +
                       row.load_energy + row.barrier_energy +
                       row.kinetic_energy;
    row.min_J = e.min_J;
    if (exact_error)
      row.exact_l2_error = (*exact_error)(u, row.time);
  }

  template struct Simulation<2>;
  template struct Simulation<3>;
} // namespace vbe
