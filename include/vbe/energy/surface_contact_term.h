#pragma once

#include <vbe/energy/contact_candidates.h>
#include <vbe/energy/contact_parameters.h>
#include <vbe/energy/energy_term.h>
#include <vbe/energy/global_energy_term.h>
#include <vbe/energy/time_dependent_term.h>
#include <vbe/energy/log_barrier.h>
#include <vbe/energy/pair_barrier.h>
#include <vbe/fem/contact_surface.h>
#include <vbe/fem/discretization.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vbe
{
  /**
   * @brief IPC contact between the surface primitives of the mesh, between
   * bodies and within one (issue 24): the barrier of pair_barrier.h on the
   * global vectors of the Discretization, a GlobalEnergyTerm of the
   * incremental potential.
   *
   * The surface is replicated (contact_surface.h), so each evaluation
   * gathers the displacement of its vertices on every rank (one all-reduce
   * of dim values per vertex), every rank evaluates every pair, and each
   * rank keeps the gradient and Hessian rows it owns. Constrained dofs
   * (clamped, prescribed) get no rows and no columns, as in the cell
   * assembly's elimination. With a Hessian projection the pair blocks are
   * made positive semi-definite (IPC's per-pair projection): the distance's
   * curvature makes them indefinite.
   */
  template <int dim>
  class SurfaceContactTerm : public GlobalEnergyTerm<dim>,
                             public TimeDependentTerm<dim>
  {
  public:
    using typename GlobalEnergyTerm<dim>::Coupling;

    /** @p stiffest_modulus: the largest Young's modulus (kappa = auto).
     * @p self_contact: pairs within one connected surface too, else only
     * between different ones (bodies). */
    SurfaceContactTerm(const Discretization<dim> &disc,
                       const ContactParameters   &parameters,
                       double                     stiffest_modulus,
                       bool                       self_contact);

    std::string
    name() const override
    {
      return "surface contact";
    }

    GlobalContribution
    evaluate(const VectorType &u,
             EvaluationLevel   level,
             HessianProjection projection) const override;

    /** The entries of the pairs closer than 2 d_hat at @p u. */
    std::vector<Coupling>
    couplings(const VectorType &u) const override;

    /** The largest a <= @p limit such that u + s dx has no contact for s
     * < a, by additive CCD of every candidate pair swept by the step
     * (infinity if the whole step is free). */
    double
    max_feasible_step(const VectorType &u,
                      const VectorType &dx,
                      double            limit) const override;

    void
    set_time(double) override
    {}

    /** With guarded evaluations, x_n = X + @p u_n (the accepted state)
     * becomes the safe state: an attempt, also the retry of one that
     * failed, is judged by its paths from x_n, not from an evaluation of
     * the failed attempt (collective). */
    void
    begin_step(const VectorType &u_n, double dt) override;

    /** True if no pair meets on the straight path to @p guess. */
    bool
    admits_guess(const VectorType &start, const VectorType &guess) const override;

    /** CCD along the boundary values' jump (admits_guess from x_n). */
    bool
    admits_boundary_motion(const VectorType &u_n,
                           const VectorType &start) const override
    {
      return admits_guess(u_n, start);
    }

    /**
     * From now on, an evaluation at u is feasible only if the straight
     * path to it from the last feasible evaluation (first: @p u_safe) is
     * free of contact; so a state reached by a minimizer that does not
     * ask max_feasible_step() (KINSOL, ROL) is free of intersections too:
     * a free path from a state without intersections ends in one. Costs
     * one CCD pass per evaluation, which Newton's feasible step makes
     * unnecessary.
     */
    void
    guard_evaluations(const VectorType &u_safe);

    /** x = X + u at every surface vertex, on every rank (collective). */
    std::vector<dealii::Point<dim>>
    positions(const VectorType &u) const;

    /** The smallest distance between candidate pairs at @p u (-1 if no
     * pair is within d_hat); collective. */
    double
    min_distance(const VectorType &u) const;

    /** The resultant contact force on each body at @p u (ContactSurface::
     * body): minus the barrier's gradient summed over the body's surface
     * vertices, constrained ones included, the force the other bodies (and
     * with self contact, the body itself) exert on it. The same on every
     * rank; collective. */
    std::vector<dealii::Tensor<1, dim>>
    body_forces(const VectorType &u) const;

    /** Each active pair's barrier gradient at @p u, on its surface
     * vertices (the resultants per body pair are made of these). The same
     * on every rank; collective. */
    std::vector<PairGradient<dim>>
    pair_gradients(const VectorType &u) const;

    /** IPC's stiffness update after an accepted step. */
    void
    adapt_stiffness(double min_distance)
    {
      kappa->adapt(min_distance, d_hat);
    }
    double
    stiffness() const
    {
      return kappa->value();
    }
    double
    previous_min_distance() const
    {
      return kappa->previous_min_distance();
    }
    /** For a checkpoint. */
    void
    restore_stiffness(double k, double previous)
    {
      kappa->restore(k, previous);
    }

    const ContactSurface<dim> &
    surface() const
    {
      return contact_surface;
    }
    double
    barrier_distance() const
    {
      return d_hat;
    }
    /** The barrier's weights of the surface (pair_barrier.h). */
    const SurfaceWeights<dim> &
    quadrature_weights() const
    {
      return weights;
    }
    /** Whether pairs within one body count (Self contact). */
    bool
    self_contact_pairs() const
    {
      return self_contact;
    }

    /** A function of the surface positions as this rank's rows of a
     * GlobalContribution: @p gradient per surface vertex into
     * out.gradient, the pair @p blocks into out.hessian (made positive
     * semi-definite if @p project); owned, unconstrained rows only. Shared
     * with the friction between surfaces. */
    void
    add_rows(const std::vector<dealii::Tensor<1, dim>>         &gradient,
             const std::vector<typename PairBarrier<dim>::Block> &blocks,
             bool                                                 project,
             GlobalContribution                                  &out) const;

    /** The (owned row, column) entries among the coordinates of each set
     * of surface vertices, sorted and unique. */
    std::vector<Coupling>
    couplings_of(
      const std::vector<std::array<unsigned int, PairBarrier<dim>::n_vertices>>
        &vertex_sets) const;

  private:
    /** The values of @p v at the surface vertices' dofs, on every rank. */
    std::vector<dealii::Tensor<1, dim>>
    gather(const VectorType &v) const;

    /** The dof if it takes part in the assembly here (owned row, or
     * any column if @p column), else invalid_dof_index. */
    dealii::types::global_dof_index
    assembled(dealii::types::global_dof_index dof, bool column) const;

    /** The earliest time in [0, 1] of contact on the straight paths from
     * @p x0 to @p x1 (conservative, additive CCD); infinity if none. */
    double
    time_of_impact(const std::vector<dealii::Point<dim>> &x0,
                   const std::vector<dealii::Point<dim>> &x1) const;

    /** With guarded evaluations: whether the path from the last safe
     * state to @p x is free (then x becomes the safe state). */
    bool
    reached_without_crossing(const std::vector<dealii::Point<dim>> &x) const;

    const Discretization<dim>      &disc;
    const ContactSurface<dim>       contact_surface;
    const SurfaceWeights<dim>       weights;
    const double                    d_hat;
    const bool                      self_contact;
    std::optional<BarrierStiffness> kappa;
    bool                            guarded = false;
    mutable std::vector<dealii::Point<dim>> safe_positions;
  };
} // namespace vbe
