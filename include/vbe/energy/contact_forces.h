#pragma once

#include <vbe/energy/contact_term.h>
#include <vbe/energy/friction_term.h>
#include <vbe/energy/surface_contact_term.h>
#include <vbe/energy/surface_friction_term.h>
#include <vbe/fem/discretization.h>

#include <deal.II/base/tensor.h>

#include <array>
#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief What one contact carries at a state: an obstacle (on every
   * body it touches), or the force on one body exerted by another (or by
   * itself: self contact, whose resultant is zero up to round-off, the
   * barrier being invariant under translation).
   */
  template <int dim>
  struct ContactResultant
  {
    /** "obstacle K", or "body A by B": the force on body A from body B
     * (A by A with self contact, or where a body's surface has several
     * pieces, a cavity, whose pairs count without self contact). */
    std::string label;
    /** The barrier's force (N; N/m in 2D) and the friction's. */
    dealii::Tensor<1, dim> normal, friction;
    /** Nodes (obstacle) or primitive pairs (bodies) closer than d_hat. */
    unsigned long long active = 0;
    /** The largest node force over its area among them (Pa). */
    double max_pressure = 0.0;
  };

  /** The contact forces of a state, as nodal fields and per contact. */
  template <int dim>
  struct ContactForceState
  {
    /** Owned vectors of the displacement's layout: the force the barrier
     * terms (obstacles and surfaces) exert on the body at each node (minus
     * their gradient there, constrained nodes included), the friction
     * terms' (empty without friction), and the pressure: |barrier| over
     * the node's area (contact_node_areas), in every component of the
     * node, 0 off the contact surface. */
    VectorType                         barrier, friction, pressure;
    std::vector<ContactResultant<dim>> resultants;
  };

  /**
   * @brief The contact forces of the terms a scene has, per node and per
   * obstacle and ordered body pair: the output of issue 27 (VTU fields and
   * contact_forces.csv). Each node and each primitive pair is counted once:
   * the obstacle sums run over the nodes this rank owns and are summed
   * over the ranks; the surface terms are replicated, so their pair sums
   * are the same on every rank.
   */
  template <int dim>
  class ContactForces
  {
  public:
    /** Any term may be nullptr (friction: only with its barrier). */
    ContactForces(const Discretization<dim>                     &disc,
                  const std::vector<dealii::types::boundary_id> &boundary_ids,
                  const ContactTerm<dim>                        *obstacles,
                  const FrictionTerm<dim>                       *friction,
                  const SurfaceContactTerm<dim>                 *surfaces,
                  const SurfaceFrictionTerm<dim>                *surface_friction);

    /** The forces at @p u (an owned vector); collective. */
    ContactForceState<dim>
    measure(const VectorType &u) const;

    /** Whether a friction term is there. */
    bool
    with_friction() const
    {
      return friction || surface_friction;
    }

    /** The labels of measure()'s resultants, in their order. */
    std::vector<std::string>
    labels() const;

  private:
    /** The resultant of obstacle @p k into @p row, its forces into @p out. */
    void
    add_obstacle(const VectorType &u, unsigned int k, ContactForceState<dim> &out,
                 ContactResultant<dim> &row) const;

    /** The pairs of the surface terms into the rows from @p first on. */
    void
    add_surfaces(const VectorType &u, ContactForceState<dim> &out,
                 std::size_t first) const;

    const Discretization<dim>      &disc;
    const ContactTerm<dim>         *obstacles;
    const FrictionTerm<dim>        *friction;
    const SurfaceContactTerm<dim>  *surfaces;
    const SurfaceFrictionTerm<dim> *surface_friction;
    /** Each node's area (contact_node_areas). */
    VectorType areas;
    /** The contact surface's nodes whose dofs this rank owns, each once. */
    std::vector<std::array<dealii::types::global_dof_index, dim>> owned_nodes;
    /** The area at each vertex of the surface terms' surface (replicated). */
    std::vector<double> vertex_areas;
  };
} // namespace vbe
