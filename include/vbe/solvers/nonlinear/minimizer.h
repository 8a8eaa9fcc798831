#pragma once

#include <vbe/energy/incremental_potential.h>
#include <vbe/solvers/linear/linear_solver_parameters.h>
#include <vbe/solvers/linear/mumps_solver.h>
#include <vbe/solvers/nonlinear/nonlinear_solver_parameters.h>

#include <deal.II/base/timer.h>

#include <limits>

#include <optional>
#include <string>
#include <vector>

namespace vbe
{
  /** One iteration of a minimizer, as written to the iteration log. */
  struct IterationRecord
  {
    unsigned int iteration         = 0;
    double       energy            = 0.0;
    double       gradient_norm     = 0.0;
    double       step_length       = 0.0; // line-search factor alpha
    double       max_step          = 0.0; // max |alpha dx|
    unsigned int linear_iterations = 0;
    std::string  direction         = "newton"; // or the fallback used
    double       energy_noise      = 0.0; // round-off band of E accepted
    /** Negative eigenvalues of this iteration's Newton matrix (the one at
     * the previous row's iterate, before any fallback): the negative
     * pivots of its MUMPS LDL^T factorization (Newton's own, or one for
     * the count with 'every_iteration'); -1: not factorized so. */
    int          negative_pivots   = -1;
  };

  /**
   * @brief What one minimization did. Whatever test stopped the backend,
   * gradient_norm (Euclidean, free dofs) and max_step_over_dt are the common
   * measures every backend reports.
   */
  struct MinimizerReport
  {
    bool         converged            = false;
    bool         infeasible_start     = false; // E(initial guess) = +inf
    /** Accepted at the iteration budget without meeting the test. */
    bool         budget_exhausted     = false;
    std::string  reason;
    unsigned int iterations           = 0;
    unsigned int linear_iterations    = 0;
    unsigned int energy_evaluations   = 0;
    unsigned int hessian_evaluations  = 0;
    unsigned int projected_fallbacks  = 0; // projected Hessian after H failed
    unsigned int regularized_fallbacks = 0; // H + w M
    unsigned int gradient_fallbacks   = 0;  // -g
    unsigned int feasibility_cuts     = 0;  // steps capped to keep J > 0
    double       initial_energy       = 0.0;
    double       final_energy         = 0.0;
    double       initial_gradient_norm = 0.0;
    double       gradient_norm        = 0.0;
    double       max_step_over_dt     = 0.0; // of the last iteration
    /** The minimum certificate of the accepted iterate
     * (CertifiedMinimizer): negative eigenvalues of the Hessian on the free
     * dofs (-1: not checked or undecided), the smallest eigenvalue of
     * H v = lambda M v (NaN: not computed), the moves along negative
     * curvature the step took. */
    int          negative_eigenvalues = -1;
    double       smallest_eigenvalue  = std::numeric_limits<double>::quiet_NaN();
    unsigned int saddle_escapes       = 0;
    std::vector<IterationRecord> history;
  };

  /**
   * @brief The stopping rule of the scene, shared by every backend so that
   * they are judged the same way.
   */
  struct ConvergenceTest
  {
    std::string test      = "relative_gradient";
    double      tolerance = 1e-8;
    double      absolute_tolerance = 1e-10;
    double      length_scale = 1.0; // body size, for the step test

    bool
    gradient_converged(double gradient_norm,
                       double initial_gradient_norm) const;
    bool
    step_converged(double max_step, double time_step) const;
    /** The largest |g| gradient_converged accepts (for the step test, which
     * looks at |g| only through the absolute tolerance, that one). */
    double
    gradient_target(double initial_gradient_norm) const;
  };

  /** The scene's 'Hessian projection' name as the enum. */
  HessianProjection
  hessian_projection_from_name(const std::string &name);

  /**
   * What @p projection guarantees of the Newton matrices: positive
   * definite when projected (the mass term only adds to that), symmetric
   * indefinite otherwise.
   */
  SymmetricMatrixKind
  matrix_kind_of(HessianProjection projection);

  /** A TimerOutput section if @p timer is set, nothing otherwise. */
  std::optional<dealii::TimerOutput::Scope>
  time_section(dealii::TimerOutput *timer, const std::string &name);

  /**
   * The start every backend without a Hessian at u_0 shares: E and grad E
   * at @p u (into @p gradient), counted, with the initial energy, |g_0|
   * and the first history row in @p report. Returns E at u, or nothing
   * when @p report is already complete: an infeasible start, or one that
   * meets the convergence test. The relative test's |g_0| is the larger
   * of |g(u)| and @p gradient_reference (Minimizer::set_gradient_reference).
   */
  template <int dim>
  std::optional<PotentialValue>
  evaluate_start(const IncrementalPotential<dim> &potential,
                 const VectorType                &u,
                 const ConvergenceTest           &convergence,
                 dealii::TimerOutput             *timer,
                 VectorType                      &gradient,
                 MinimizerReport                 &report,
                 double                           gradient_reference = 0);

  /** @brief A nonlinear backend: minimizes E over u (constraints kept). */
  template <int dim>
  class Minimizer
  {
  public:
    virtual ~Minimizer() = default;

    /**
     * Minimizes @p potential starting from @p u, which must carry the
     * boundary values; on return u is the last accepted iterate.
     */
    virtual MinimizerReport
    minimize(const IncrementalPotential<dim> &potential,
             VectorType                      &u,
             double                           time_step) = 0;

    /**
     * Forgets what it carries from one step to the next (a lagged
     * preconditioner), so that the steps after a checkpoint take the path
     * a run resumed from that checkpoint takes.
     */
    virtual void
    forget_reused_state() = 0;

    /**
     * The |g_0| of the relative gradient test of the following minimize()
     * calls, where it is larger than the initial guess's: a minimization
     * that continues a step (after an escape from a saddle, whose start
     * has a small gradient) is judged against the step's start. 0: the
     * initial guess's, as usual.
     */
    void
    set_gradient_reference(const double gradient_norm)
    {
      gradient_reference = gradient_norm;
    }

    /**
     * A shift w > -lambda_min of the pencil (H, M) known from a minimum
     * certificate, for the following minimize() calls (0: none). A
     * backend that regularizes indefinite Hessians may start from H + w M,
     * which is positive definite near where lambda_min was measured; the
     * others ignore it.
     */
    virtual void
    set_curvature_shift(const double shift)
    {
      (void)shift;
    }

  protected:
    double gradient_reference = 0.0;
  };
} // namespace vbe
