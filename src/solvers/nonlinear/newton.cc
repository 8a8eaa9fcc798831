#include <vbe/solvers/linear/inertia_solver.h>
#include <vbe/solvers/linear/matrix_free_multigrid.h>
#include <vbe/solvers/nonlinear/newton.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace vbe
{
  namespace
  {
    /** A finite descent direction, with a margin against round-off: an
     * indefinite H (or CG on one) shows up here. */
    bool
    is_descent_direction(const VectorType &gradient, const VectorType &direction)
    {
      if (!std::isfinite(direction.l2_norm()))
        return false;
      const double slope = gradient * direction;
      return slope < -1e-12 * gradient.l2_norm() * direction.l2_norm();
    }
  } // namespace

  template <int dim>
  NewtonMinimizer<dim>::NewtonMinimizer(
    const NonlinearSolverParameters &parameters_,
    const LinearSolverParameters    &linear_parameters_,
    const ConvergenceTest           &convergence_,
    MultigridData                    multigrid,
    const MassOperator<dim>         *mass_,
    dealii::TimerOutput             *timer_)
    : parameters(parameters_)
    , linear_parameters(linear_parameters_)
    , convergence(convergence_)
    , linear_solver(linear_parameters_,
                    std::move(multigrid),
                    matrix_kind_of(
                      hessian_projection_from_name(parameters_.hessian_projection)))
    , mass(mass_)
    , timer(timer_)
    , projection(hessian_projection_from_name(parameters_.hessian_projection))
  {}

  template <int dim>
  NewtonMinimizer<dim>::~NewtonMinimizer() = default;

  template <int dim>
  void
  NewtonMinimizer<dim>::use_matrix_free(
    std::unique_ptr<MatrixFreeMultigrid<dim>> solver)
  {
    matrix_free = std::move(solver);
  }

  template <int dim>
  bool
  NewtonMinimizer<dim>::try_direction(const MatrixType &matrix,
                                      const VectorType &gradient,
                                      const double      tolerance,
                                      VectorType       &direction,
                                      IterationRecord  &record,
                                      const bool        newton_matrix)
  {
    LinearSolveReport solve;
    {
      // Factorization or preconditioner build, apart from the solve.
      auto scope = time_section(timer, "linear setup");
      solve      = linear_solver.setup(matrix);
    }
    if (newton_matrix)
      record.negative_pivots = solve.negative_pivots;
    if (newton_matrix && count_inertia && record.negative_pivots < 0)
      {
        if (!inertia_solver)
          inertia_solver = make_inertia_solver(linear_parameters);
        record.negative_pivots = inertia_solver->setup(matrix).negative_pivots;
      }
    if (solve.success)
      {
        auto scope = time_section(timer, "linear solve");
        VectorType rhs(gradient);
        rhs *= -1.0;
        direction = 0.0;
        solve     = linear_solver.solve(direction, rhs, tolerance);
        record.linear_iterations += solve.iterations;
      }
    return solve.success && is_descent_direction(gradient, direction);
  }

  template <int dim>
  bool
  NewtonMinimizer<dim>::try_matrix_free_direction(const double      mass_shift,
                                                  const VectorType &gradient,
                                                  const double      tolerance,
                                                  VectorType       &direction,
                                                  IterationRecord  &record)
  {
    LinearSolveReport solve;
    {
      auto scope = time_section(timer, "linear setup");
      solve      = matrix_free->setup(mass_shift);
    }
    if (solve.success)
      {
        auto       scope = time_section(timer, "linear solve");
        VectorType rhs(gradient);
        rhs *= -1.0;
        direction = 0.0;
        solve     = matrix_free->solve(direction, rhs, tolerance);
        record.linear_iterations += solve.iterations;
      }
    return solve.success && is_descent_direction(gradient, direction);
  }

  /**
   * One call of minimize(): the iterate, its gradient and the report, with
   * the phases of a Newton iteration as methods. The matrices and the
   * linear solver stay with the NewtonMinimizer, which keeps them from one
   * call to the next.
   */
  template <int dim>
  class NewtonMinimizer<dim>::Solve
  {
  public:
    Solve(NewtonMinimizer<dim>            &newton,
          const IncrementalPotential<dim> &potential,
          VectorType                      &u,
          const double                     time_step)
      : newton(newton)
      , parameters(newton.parameters)
      , potential(potential)
      , disc(potential.discretization())
      , u(u)
      , time_step(time_step)
    {
      disc.reinit_vector(gradient);
      disc.reinit_vector(direction);
      disc.reinit_vector(trial);
      disc.reinit_vector(trial_gradient);
    }

    /** Newton's iteration from u_0 until a decision or a failure. */
    MinimizerReport
    run()
    {
      if (!start())
        return report;
      for (unsigned int iteration = 0;; ++iteration)
        {
          // |g| at the iterate, for every test of this iteration (the
          // assemblies below rewrite g at the same u).
          const double gradient_norm = gradient.l2_norm();
          record_iterate(iteration, gradient_norm);
          if (decided(iteration, gradient_norm))
            return report;
          if (!hessian_current)
            reassemble_hessian();

          const double tolerance = linear_tolerance(iteration, gradient_norm);
          IterationRecord record;
          record.iteration = iteration + 1;
          find_direction(tolerance, gradient_norm, record);
          disc.homogeneous_constraints.distribute(direction);
          const double slope = gradient * direction;
          if (correction_at_round_off(record))
            {
              finish_at_round_off(iteration, record);
              return report;
            }
          report.linear_iterations += record.linear_iterations;

          double alpha = feasible_step();
          std::optional<PotentialValue> trial_value =
            line_search(slope, gradient_norm, alpha, record);
          if (!trial_value)
            {
              report.reason =
                "line search found no decrease in " +
                std::to_string(parameters.max_backtracking_steps) +
                " reductions (direction: " + record.direction + ")";
              return report;
            }
          accept_step(alpha, record, *trial_value);
        }
    }

  private:
    /**
     * E, g and H at u_0, counted; false, with the report complete, if u_0
     * is infeasible.
     */
    bool
    start()
    {
      current = assemble(newton.projection, false);
      ++report.energy_evaluations;
      ++report.hessian_evaluations;
      if (!current.feasible)
        {
          report.reason = "the initial guess is infeasible (J <= 0 at a "
                          "quadrature point of a model undefined there)";
          report.infeasible_start = true;
          report.final_energy = current.value;
          return false;
        }
      report.initial_energy        = current.value;
      // The relative test's |g_0|: the start's, or the step's when this
      // minimization continues it (set_gradient_reference).
      report.initial_gradient_norm =
        std::max(gradient.l2_norm(), newton.gradient_reference);
      previous_gradient_norm = gradient.l2_norm();
      return true;
    }

    /**
     * The report as of the current iterate: |g| and E complete the last
     * history row (the first one at iteration 0).
     */
    void
    record_iterate(const unsigned int iteration, const double gradient_norm)
    {
      report.iterations    = iteration;
      report.gradient_norm = gradient_norm;
      report.final_energy  = current.value;
      if (!report.history.empty())
        {
          report.history.back().gradient_norm = gradient_norm;
          report.history.back().energy        = current.value;
        }
      else
        report.history.push_back({0, current.value, gradient_norm});
    }

    /**
     * The convergence decision at the top of an iteration: true, with the
     * reason in the report, if the iteration stops here (converged, a
     * non-finite gradient, the budget reached, the iteration limit).
     */
    bool
    decided(const unsigned int iteration, const double gradient_norm)
    {
      const ConvergenceTest &convergence = newton.convergence;
      if (convergence.gradient_converged(gradient_norm,
                                         report.initial_gradient_norm) ||
          (iteration > 0 &&
           convergence.step_converged(report.history.back().max_step,
                                      time_step)))
        {
          report.converged = true;
          report.reason    = "converged";
          return true;
        }
      if (!std::isfinite(gradient_norm))
        {
          report.reason = "non-finite gradient";
          return true;
        }
      if (parameters.iteration_budget > 0 &&
          iteration == parameters.iteration_budget)
        {
          report.converged        = true; // accepted, as asked
          report.budget_exhausted = true;
          report.reason = "accepted at the budget of " +
                          std::to_string(parameters.iteration_budget) +
                          " iterations (unconverged)";
          return true;
        }
      if (iteration == parameters.max_iterations)
        {
          report.reason = "no convergence in " +
                          std::to_string(parameters.max_iterations) +
                          " iterations (|g| = " +
                          std::to_string(gradient_norm) + ")";
          return true;
        }
      return false;
    }

    /** H (and g, E) at the iterate the last line search accepted. */
    void
    reassemble_hessian()
    {
      current = assemble(newton.projection, true);
      ++report.hessian_evaluations;
    }

    /**
     * E, g and the Newton matrix at u with @p projection: assembled, or
     * the matrix-free tangent linearized at u. Matrix-free, E and g at u
     * are not evaluated again where the line search already has them
     * (@p value_known: current and gradient are at u).
     */
    PotentialValue
    assemble(const HessianProjection projection, const bool value_known)
    {
      auto scope = time_section(newton.timer, "assembly");
      if (!newton.matrix_free)
        return potential.evaluate(u, EvaluationLevel::hessian, &gradient,
                                  &newton.hessian, projection);
      PotentialValue value =
        value_known ? current :
                      potential.evaluate(u, EvaluationLevel::gradient, &gradient);
      if (value.feasible)
        newton.matrix_free->linearize(u, projection);
      return value;
    }

    /**
     * Inexact Newton: the linear tolerance follows the residual
     * (Eisenstat-Walker, if the scene asks for it), and in the iteration
     * expected to be the last, the stopping test.
     */
    double
    linear_tolerance(const unsigned int iteration, const double gradient_norm)
    {
      const LinearSolverParameters &linear    = newton.linear_parameters;
      double                        tolerance = linear.relative_tolerance;
      if (linear.forcing_term == "eisenstat_walker" && iteration > 0)
        {
          const double ratio = gradient_norm / previous_gradient_norm;
          double       eta   = 0.9 * ratio * ratio;
          if (0.9 * forcing * forcing > 0.1)
            eta = std::max(eta, 0.9 * forcing * forcing);
          forcing   = std::min(0.1, eta);
          tolerance = std::max(tolerance, forcing);
          tolerance = last_iteration_tolerance(tolerance, ratio, gradient_norm);
        }
      else if (linear.forcing_term == "eisenstat_walker")
        {
          forcing   = first_forcing(gradient_norm);
          tolerance = std::max(tolerance, forcing);
        }
      previous_gradient_norm = gradient_norm;
      return tolerance;
    }

    /**
     * The first solve has no history. Newton's convergence doubles the
     * decades of |g| it gains each iteration, so the first iteration's
     * decades set how many follow: 0.1 (one decade) costs a strict test
     * one more iteration on a mildly nonlinear step. The first solve
     * therefore asks for the square root of the reduction the stopping
     * test wants (sqrt(Tolerance) for the relative test), within
     * [Relative tolerance, 0.1]; a more nonlinear step loosens the next
     * solves through Eisenstat-Walker's ratio.
     */
    double
    first_forcing(const double gradient_norm) const
    {
      const double target =
        newton.convergence.gradient_target(report.initial_gradient_norm);
      return std::clamp(std::sqrt(target / gradient_norm),
                        newton.linear_parameters.relative_tolerance,
                        0.1);
    }

    /**
     * Eisenstat-Walker's model knows the residual's history, not the
     * stopping test. Where the model expects the next |g| (|g| ratio^2,
     * quadratic convergence) to pass the test, a linear residual above what
     * the model leaves of the test's target would cost one more Newton
     * iteration, and one far below it CG iterations no test needs: that
     * solve goes to half of what is left (after Kelley 1995, sec. 6.3),
     * within [Relative tolerance, 0.1].
     */
    double
    last_iteration_tolerance(const double tolerance,
                             const double ratio,
                             const double gradient_norm) const
    {
      const double target =
        newton.convergence.gradient_target(report.initial_gradient_norm);
      const double predicted = gradient_norm * ratio * ratio;
      if (!(predicted <= target))
        return tolerance;
      return std::clamp(0.5 * (target - predicted) / gradient_norm,
                        newton.linear_parameters.relative_tolerance,
                        0.1);
    }

    /**
     * The search direction, down the fallback chain: H dx = -g, then the
     * projected Hessian, then H + w M, then -g; the fallback used is in
     * @p record and counted in the report.
     */
    void
    find_direction(const double     tolerance,
                   const double     gradient_norm,
                   IterationRecord &record)
    {
      bool found =
        newton.matrix_free ?
          newton.try_matrix_free_direction(0, gradient, tolerance, direction,
                                           record) :
          newton.try_direction(newton.hessian, gradient, tolerance, direction,
                               record, true);
      const bool shifted =
        newton.curvature_shift > 0 && newton.mass != nullptr;
      if (!found && shifted)
        found = try_regularized_hessian(tolerance, record,
                                        newton.curvature_shift);
      if (!found && newton.projection == HessianProjection::none)
        found = try_projected_hessian(tolerance, record);
      if (!found && newton.mass != nullptr && !shifted)
        found = try_regularized_hessian(tolerance, record);
      if (!found)
        {
          // Steepest descent, with a step of 1% of the body size.
          direction.equ(-0.01 * newton.convergence.length_scale / gradient_norm,
                        gradient);
          record.direction = "gradient";
          ++report.gradient_fallbacks;
        }
    }

    /** The first fallback: the Hessian projected at each quadrature point. */
    bool
    try_projected_hessian(const double tolerance, IterationRecord &record)
    {
      assemble(HessianProjection::quadrature_point, true);
      ++report.hessian_evaluations;
      const bool found =
        newton.matrix_free ?
          newton.try_matrix_free_direction(0, gradient, tolerance, direction,
                                           record) :
          newton.try_direction(newton.hessian, gradient, tolerance, direction,
                               record);
      if (found)
        {
          record.direction = "projected";
          ++report.projected_fallbacks;
        }
      return found;
    }

    /** The second fallback: H + w M, w growing tenfold from @p first_w
     * (0: 1e-3 |H|/|M|). */
    bool
    try_regularized_hessian(const double     tolerance,
                            IterationRecord &record,
                            const double     first_w = 0)
    {
      const MatrixType &hessian     = newton.hessian;
      MatrixType       &regularized = newton.regularized;
      // Matrix-free: the largest diagonal entry stands for |H|.
      const double stiffness = newton.matrix_free ?
                                 newton.matrix_free->max_diagonal() :
                                 hessian.linfty_norm();
      const double scale =
        stiffness / std::max(newton.mass->scale(), 1e-300);
      double w     = first_w > 0 ? first_w : 1e-3 * scale;
      bool   found = false;
      for (unsigned int k = 0;
           !found && k < parameters.regularization_attempts;
           ++k, w *= 10)
        {
          if (newton.matrix_free)
            found = newton.try_matrix_free_direction(w, gradient, tolerance,
                                                     direction, record);
          else
            {
              regularized.copy_from(hessian);
              regularized.add(w, newton.mass->matrix());
              found = newton.try_direction(regularized, gradient, tolerance,
                                           direction, record);
            }
          if (found)
            {
              record.direction = "regularized";
              ++report.regularized_fallbacks;
            }
        }
      return found;
    }

    /**
     * A Newton correction at the round-off of the coordinates means the
     * iterate is the minimizer to machine precision, whatever |g| says: on
     * stiff bodies the round-off of g itself can exceed the tolerance, and
     * no further iteration can lower it.
     */
    bool
    correction_at_round_off(const IterationRecord &record) const
    {
      return record.direction != "gradient" &&
             record.direction != "regularized" &&
             direction.linfty_norm() <=
               1e-13 * std::max(newton.convergence.length_scale,
                                u.linfty_norm());
    }

    /** Takes that correction whole and ends the iteration there. */
    void
    finish_at_round_off(const unsigned int iteration, IterationRecord &record)
    {
      u.add(1.0, direction);
      {
        auto scope = time_section(newton.timer, "assembly");
        current = potential.evaluate(u, EvaluationLevel::gradient, &gradient);
      }
      ++report.energy_evaluations;
      record.step_length   = 1.0;
      record.max_step      = direction.linfty_norm();
      record.gradient_norm = gradient.l2_norm();
      record.energy        = current.value;
      report.history.push_back(record);
      report.iterations       = iteration + 1;
      report.gradient_norm    = record.gradient_norm;
      report.final_energy     = current.value;
      report.max_step_over_dt = record.max_step / time_step;
      report.linear_iterations += record.linear_iterations;
      report.converged = current.feasible;
      report.reason    = current.feasible ?
                           "converged (Newton correction at round-off)" :
                           "infeasible at round-off";
    }

    /**
     * The filter: the full step, or 0.9 of the largest one that keeps J > 0
     * (and the contact feasible) where a model is undefined beyond.
     */
    double
    feasible_step()
    {
      double alpha = 1.0;
      auto   scope = time_section(newton.timer, "line search");
      // Only a cut below the full step matters here.
      const double feasible = potential.max_feasible_step(u, direction, 1.0);
      if (feasible <= 1.0)
        {
          alpha = 0.9 * feasible;
          ++report.feasibility_cuts;
        }
      return alpha;
    }

    /**
     * Backtracking Armijo line search on E from @p alpha, into trial (and
     * its gradient): E at the accepted step, or nothing.
     *
     * Near the minimum the predicted decrease c a g.dx falls below the
     * round-off of E: E is a sum of pieces that cancel (in psi, mu/2 (tr C
     * - 3) keeps only eps/strain^2 of relative precision), so E can no
     * longer tell steps apart. Its round-off is bounded by 100 eps times
     * the summed absolute size of the pieces (PotentialValue::magnitude).
     * Within that band |g| decides (gradient_decides()). Non-finite or
     * infeasible energies are rejected.
     */
    std::optional<PotentialValue>
    line_search(const double     slope,
                const double     gradient_norm,
                double          &alpha,
                IterationRecord &record)
    {
      auto         scope = time_section(newton.timer, "line search");
      const double noise =
        100 * std::numeric_limits<double>::epsilon() * current.magnitude;
      record.energy_noise = noise;
      for (unsigned int k = 0; k <= parameters.max_backtracking_steps; ++k)
        {
          trial = u;
          trial.add(alpha, direction);
          // The first step is usually accepted: get its gradient too.
          const auto level =
            k == 0 ? EvaluationLevel::gradient : EvaluationLevel::value;
          const PotentialValue trial_value =
            potential.evaluate(trial, level, &trial_gradient);
          ++report.energy_evaluations;
          if (!trial_value.feasible || !std::isfinite(trial_value.value))
            {
              alpha *= parameters.backtracking_factor;
              continue;
            }
          const bool armijo =
            trial_value.value <=
            current.value + parameters.armijo_constant * alpha * slope;
          if (armijo)
            {
              if (k > 0)
                potential.evaluate(trial, EvaluationLevel::gradient,
                                   &trial_gradient);
              return trial_value;
            }
          if (trial_value.value - current.value <= noise &&
              gradient_decides(k, gradient_norm))
            return trial_value;
          alpha *= parameters.backtracking_factor;
        }
      return std::nullopt;
    }

    /**
     * Where E cannot decide, |g| at the trial point does: the full step if
     * it halves |g| (the quadratic regime), a shorter one if it lowers |g|
     * at all (e.g. with a projected Hessian, which is not the exact one, so
     * convergence is only linear there).
     */
    bool
    gradient_decides(const unsigned int k, const double gradient_norm)
    {
      if (k > 0)
        potential.evaluate(trial, EvaluationLevel::gradient, &trial_gradient);
      const double trial_norm = trial_gradient.l2_norm();
      return trial_norm <= (k == 0 ? 0.5 : 1.0) * gradient_norm &&
             !(k > 0 && trial_norm >= gradient_norm);
    }

    /** Records the iteration and moves to the accepted trial point. */
    void
    accept_step(const double          alpha,
                IterationRecord      &record,
                const PotentialValue &trial_value)
    {
      record.step_length      = alpha;
      record.max_step         = alpha * direction.linfty_norm();
      report.max_step_over_dt = record.max_step / time_step;
      report.history.push_back(record);
      u.swap(trial);
      gradient.swap(trial_gradient);
      current         = trial_value;
      hessian_current = false;
    }

    NewtonMinimizer<dim>            &newton;
    const NonlinearSolverParameters &parameters;
    const IncrementalPotential<dim> &potential;
    const Discretization<dim>       &disc;
    VectorType                      &u;
    const double                     time_step;

    VectorType      gradient, direction, trial, trial_gradient;
    MinimizerReport report;
    PotentialValue  current; // E at u
    // Whether the Hessian was assembled at u (only u_0 has one so far).
    bool   hessian_current        = true;
    double previous_gradient_norm = 0.0;
    double forcing                = 0.1; // Eisenstat-Walker's eta
  };

  template <int dim>
  MinimizerReport
  NewtonMinimizer<dim>::minimize(const IncrementalPotential<dim> &potential,
                                 VectorType                      &u,
                                 const double                     time_step)
  {
    if (!matrices_ready && !matrix_free)
      {
        const auto &disc = potential.discretization();
        disc.reinit_matrix(hessian);
        if (mass)
          disc.reinit_matrix(regularized);
        matrices_ready = true;
      }
    Solve                 solve(*this, potential, u, time_step);
    const MinimizerReport report = solve.run();
    if (matrix_free)
      matrix_free->release_tangent();
    return report;
  }

  template class NewtonMinimizer<2>;
  template class NewtonMinimizer<3>;
} // namespace vbe
