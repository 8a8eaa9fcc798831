#pragma once

#include <vbe/energy/contact_parameters.h>
#include <vbe/energy/log_barrier.h>
#include <vbe/energy/energy_term.h>
#include <vbe/energy/time_dependent_term.h>
#include <vbe/fem/discretization.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/point.h>

#include <array>
#include <memory>
#include <optional>
#include <vector>

namespace vbe
{
  /** What the contact did at one state (the same on every rank). */
  struct ContactMeasure
  {
    double min_distance = -1.0; // smallest node-obstacle distance (m)
    unsigned long long n_nodes = 0; // surface nodes that may touch
    /** Sum over the obstacles of the magnitude of the resultant force
     * between obstacle and body (N; N/m in 2D): the weight of a resting
     * body, twice the squeezing force between two plates. */
    double force = 0.0;
  };

  /**
   * @brief Contact with rigid obstacles as an energy (Incremental Potential
   * Contact, Li et al. 2020): B(x) = kappa sum_nodes w_i b(d_i(x)), with
   * the log barrier b(d) = -(d - d_hat)^2 ln(d / d_hat) for 0 < d < d_hat
   * (zero beyond, +inf at and below 0) and d_i the distance of surface
   * node i (x = X + u, a support point of the element) to each obstacle.
   * The weight w_i is the integral of the node's shape function over the
   * contact faces (the share of a uniform pressure it carries; where an
   * element gives a node zero, as P2 triangles do, the face's area is
   * split evenly), so B approximates a surface integral and a flat face
   * pressed uniformly rests flat. The largest feasible step
   * solves d(x + s dx) = 0 exactly (continuous collision detection against
   * planes and spheres), so a line search never accepts a penetrating
   * state. With degree-1 elements no point of a face crosses a plane when
   * its nodes do not (the distance is multilinear on the face).
   */
  template <int dim>
  class ContactTerm : public EnergyTerm<dim>, public TimeDependentTerm<dim>
  {
  public:
    /** @p body_stiffness: the largest Young's modulus (for kappa = auto). */
    ContactTerm(const Discretization<dim> &discretization,
                const ContactParameters   &parameters,
                double                     body_stiffness);

    std::string
    name() const override
    {
      return "barrier";
    }

    void
    add_cell_contribution(const CellData<dim> &cell,
                          EvaluationLevel      level,
                          CellContribution    &out) const override;

    bool
    restricts_steps() const override
    {
      return true;
    }

    double
    max_feasible_step(const CellData<dim>                       &cell,
                      const std::vector<dealii::Tensor<2, dim>> &dF,
                      double limit) const override;

    void
    set_time(double time) override;

    /** Moves free nodes that the obstacles' move put closer than d_hat / 4
     * (or inside) out to d_hat / 2 along the obstacle's normal. */
    void
    make_admissible(VectorType &x) const override;

    /** True if no node touches an obstacle on the way to @p guess. */
    bool
    admits_guess(const VectorType &start, const VectorType &guess) const override
    {
      return step_to_contact(start, guess) > 1.0;
    }

    /** The fraction of the straight path from X + @p from to X + @p to
     * (owned vectors) at which a node first touches an obstacle; infinity
     * if none does (collective). A start guess beyond 1 is reachable. */
    double
    step_to_contact(const VectorType &from, const VectorType &to) const;

    /** Smallest distance and total force at @p u (owned vector; collective). */
    ContactMeasure
    measure(const VectorType &u) const;

    /** The resultant force of all obstacles on each of @p n_bodies bodies
     * at @p u, @p body_of_cell giving the body of each locally owned cell
     * by its active cell index (the same on every rank; collective). */
    std::vector<dealii::Tensor<1, dim>>
    body_forces(const VectorType                &u,
                const std::vector<unsigned int> &body_of_cell,
                unsigned int                     n_bodies) const;

    /** Adds the force of obstacle @p k on each contact node at @p u (minus
     * the barrier's gradient of that obstacle, constrained dofs included)
     * into @p force, an owned vector; the caller compresses (add). */
    void
    add_nodal_forces(const VectorType &u, unsigned int k,
                     VectorType &force) const;

    /** IPC's stiffness update after an accepted step with @p min_distance. */
    void
    adapt_stiffness(double min_distance);

    double
    barrier_distance() const
    {
      return d_hat;
    }
    double
    stiffness() const
    {
      return kappa_state->value();
    }
    /** For a checkpoint: kappa and the previous step's smallest distance. */
    void
    restore_stiffness(double kappa, double previous_min_distance);
    double
    previous_min_distance() const
    {
      return kappa_state->previous_min_distance();
    }

    /** A surface node of an owned cell: its dofs, reference position and
     * area weight (summed over the cell's contact faces). */
    struct Node
    {
      std::array<unsigned int, dim> local_dofs;
      dealii::Point<dim>            X;
      double                        weight = 0.0;

      /** x = X + u at the node, from the cell's values @p local of u. */
      dealii::Point<dim>
      position(const dealii::Vector<double> &local) const
      {
        dealii::Point<dim> x = X;
        for (unsigned int c = 0; c < dim; ++c)
          x[c] += local(local_dofs[c]);
        return x;
      }
    };
    /** Distance of x to obstacle k, its gradient n (unit) and Hessian. */
    double
    distance(unsigned int k, const dealii::Point<dim> &x,
             dealii::Tensor<1, dim> &n, dealii::Tensor<2, dim> *hessian) const;

    /** The contact nodes of the owned cell of this active cell index. */
    const std::vector<Node> &
    nodes_of(const unsigned int active_cell_index) const
    {
      return cell_nodes[active_cell_index];
    }
    unsigned int
    n_obstacles() const
    {
      return parameters.obstacles.size();
    }
    /** The barrier's normal force on a node of @p weight at distance d. */
    double
    normal_force(const double d, const double weight) const
    {
      return d > 0 && d < d_hat ?
               -stiffness() * weight * log_barrier(d, d_hat)[1] :
               0.0;
    }

  private:
    /** Fills cell_nodes with the nodes of the contact faces of the owned
     * cells; returns the mean face size (sqrt of the area in 3D) over all
     * ranks, the length that the automatic kappa divides by. */
    double
    collect_surface_nodes();

    /** The smallest s > 0 at which x + s q touches an obstacle (or inf). */
    double
    time_of_impact(const dealii::Point<dim> &x, const dealii::Tensor<1, dim> &q) const;


    const Discretization<dim> &disc;
    ContactParameters          parameters;
    double                     d_hat;
    /** Set once the mean face size is known (in the constructor). */
    std::optional<BarrierStiffness> kappa_state;
    /** Per active cell index: its contact nodes (empty for most cells). */
    std::vector<std::vector<Node>> cell_nodes;
    /** Plane offsets or sphere centres at the current time. */
    std::vector<std::unique_ptr<dealii::FunctionParser<dim>>> positions;
    std::vector<dealii::Tensor<1, dim>> centre; // sphere centre
    std::vector<double>                 offset; // plane offset
  };

  /**
   * The lumped area of each node of the boundary faces with @p boundary_ids
   * (empty: all): the integral of its shape function over those faces with
   * the mapping (the row sum of the face mass matrix), in every component
   * of the node (an owned vector; 0 off the surface). Where an element
   * gives a node zero (P2 triangles' vertices) the face's area is split
   * evenly, as for the obstacle barrier's weights, so that the barrier
   * force of a node over its area is kappa |b'(d)|. Collective.
   */
  template <int dim>
  VectorType
  contact_node_areas(const Discretization<dim>                     &disc,
                     const std::vector<dealii::types::boundary_id> &boundary_ids);
} // namespace vbe
