#pragma once

#include <vbe/energy/global_energy_term.h>
#include <vbe/energy/pair_friction.h>
#include <vbe/energy/surface_contact_term.h>
#include <vbe/energy/time_dependent_term.h>

#include <memory>
#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief IPC's lagged, smoothed Coulomb friction between surface
   * primitives (issue 24; Li et al. 2020, section 5): the potential of
   * pair_friction.h over the pairs of a SurfaceContactTerm that are closer
   * than d_hat at the start of the step, a GlobalEnergyTerm of E_n.
   *
   * begin_step() lags, from x_n, each active pair's normal force lambda
   * (the barrier's, with its kappa of that moment), its closest-point
   * weights and its normal; during the step D is a fixed function of x,
   * so each step stays a minimization. The lagged state is recomputed from
   * u_n at every attempt, so a resumed run (u_n and kappa from the
   * checkpoint) lags the same pairs to the bit. Like the barrier, the
   * surface is replicated: every rank evaluates every pair and keeps its
   * owned rows. D is dissipation: in E_n, not in the stored energies.
   */
  template <int dim>
  class SurfaceFrictionTerm : public GlobalEnergyTerm<dim>,
                              public TimeDependentTerm<dim>
  {
  public:
    using typename GlobalEnergyTerm<dim>::Coupling;

    /** @p coefficient mu, @p slip_velocity eps_v (the smoothing width is
     * eps_v dt). */
    SurfaceFrictionTerm(std::shared_ptr<const SurfaceContactTerm<dim>> contact,
                        double coefficient,
                        double slip_velocity);

    std::string
    name() const override
    {
      return "surface friction";
    }

    /** D at @p u; its Hessian is positive semi-definite already, so
     * @p projection changes nothing. */
    GlobalContribution
    evaluate(const VectorType &u,
             EvaluationLevel   level,
             HessianProjection projection) const override;

    /** The entries of the lagged pairs. */
    std::vector<Coupling>
    couplings(const VectorType &u) const override;

    /** Friction limits no step: infinity. */
    double
    max_feasible_step(const VectorType &u,
                      const VectorType &dx,
                      double            limit) const override;

    void
    set_time(double) override
    {
    }

    /** Lags the pairs closer than d_hat at x_n = X + @p u_n (collective). */
    void
    begin_step(const VectorType &u_n, double dt) override;

    /** The resultant friction force on each body at @p u (ContactSurface::
     * body): minus D's gradient summed over the body's surface vertices,
     * as SurfaceContactTerm::body_forces() for the barrier. The same on
     * every rank; collective. */
    std::vector<dealii::Tensor<1, dim>>
    body_forces(const VectorType &u) const;

    /** Each lagged pair's gradient of D at @p u, on its surface vertices
     * (empty before the first step). The same on every rank; collective. */
    std::vector<PairGradient<dim>>
    pair_gradients(const VectorType &u) const;

    /** The lagged pairs (the same on every rank). */
    const std::vector<FrictionPair<dim>> &
    pairs() const
    {
      return lagged;
    }

  private:
    std::shared_ptr<const SurfaceContactTerm<dim>> contact;
    double                                         mu;
    double                                         eps_v;
    double                                         eps = 0.0; // eps_v dt
    std::vector<dealii::Point<dim>>                x_n;
    std::vector<FrictionPair<dim>>                 lagged;
  };
} // namespace vbe
