#include <vbe/solvers/nonlinear/kinsol_minimizer.h>

#include <deal.II/sundials/kinsol.h>

#include <cmath>
#include <limits>
#include <optional>

namespace vbe
{
  namespace
  {
    using Kinsol = dealii::SUNDIALS::KINSOL<VectorType>;

    typename Kinsol::AdditionalData::SolutionStrategy
    strategy_from_name(const std::string &name)
    {
      if (name == "newton")
        return Kinsol::AdditionalData::newton;
      if (name == "picard")
        return Kinsol::AdditionalData::picard;
      if (name == "fixed_point")
        return Kinsol::AdditionalData::fixed_point;
      return Kinsol::AdditionalData::linesearch;
    }

    /** @p callback's value, or -1 if it throws. */
    template <typename Callback>
    int
    without_exceptions(const Callback &callback)
    {
      try
        {
          return callback();
        }
      catch (...)
        {
          return -1;
        }
    }

    /**
     * One KINSOL minimization after a start that did not end it: the
     * scaling, the state KINSOL's callbacks share, the callbacks
     * themselves, the run and the verdict, in that order.
     */
    template <int dim>
    class KinsolRun
    {
    public:
      /** @p gradient: grad E at the initial guess @p u, which the report
       * already holds the start of. */
      KinsolRun(const IncrementalPotential<dim> &potential,
                const NonlinearSolverParameters &parameters,
                const ConvergenceTest           &convergence,
                MatrixType                      &hessian,
                LinearSolver                    &linear_solver,
                dealii::TimerOutput             *timer,
                const VectorType                &u,
                VectorType                      &gradient,
                MinimizerReport                 &report)
        : potential(potential)
        , disc(potential.discretization())
        , settings(parameters.kinsol)
        , max_iterations(parameters.max_iterations)
        , projection(
            hessian_projection_from_name(parameters.hessian_projection))
        , convergence(convergence)
        , hessian(hessian)
        , linear_solver(linear_solver)
        , timer(timer)
        , u(u)
        , gradient(gradient)
        , report(report)
      {
        set_scaling();
        for (VectorType *v : {&previous_point, &last_point, &work})
          disc.reinit_vector(*v);
        last_point = u;
      }

      /**
       * KINSOL's stopping tolerance on its scaled residual, the fixed-point
       * map set up first if that is the strategy; nothing (and the reason
       * in the report) if that setup fails.
       */
      std::optional<double>
      function_tolerance()
      {
        const double target = gradient_target();
        const double n_dofs = static_cast<double>(disc.dof_handler.n_dofs());
        double function_tolerance = target / std::sqrt(n_dofs) * f_scale;
        if (settings.strategy == "fixed_point")
          {
            if (!start_fixed_point())
              return std::nullopt;
            const double step_per_force =
              work.linfty_norm() / report.initial_gradient_norm;
            function_tolerance = 0.1 * target * step_per_force * u_scale;
          }
        if (settings.function_tolerance > 0)
          function_tolerance = settings.function_tolerance;
        return function_tolerance;
      }

      /** KINSOL from the initial guess: its last iterate. */
      VectorType
      run(const double function_tolerance)
      {
        typename Kinsol::AdditionalData data(
          strategy_from_name(settings.strategy),
          max_iterations,
          function_tolerance,
          settings.step_tolerance,
          false,
          settings.maximum_setup_calls,
          settings.maximum_newton_step,
          0.0,
          settings.maximum_beta_failures,
          settings.anderson_subspace);
        Kinsol kinsol(data, disc.communicator());
        connect_callbacks(kinsol);

        VectorType solution(u);
        try
          {
            report.iterations = kinsol.solve(solution);
          }
        catch (const std::exception &e)
          {
            report.reason = std::string("KINSOL failed: ") + e.what();
          }
        return solution;
      }

      /**
       * Judges @p solution by the common measure, never by KINSOL's own
       * verdict: the final energy, |g|, the last step and, unless it
       * converged, the reason in words, into the report.
       */
      void
      judge(const VectorType &solution, const double time_step)
      {
        PotentialValue final_value;
        {
          auto scope  = time_section(timer, "assembly");
          final_value = potential.evaluate(solution, EvaluationLevel::gradient,
                                           &gradient);
        }
        ++report.energy_evaluations;
        if (final_value.feasible)
          record_iterate({0, final_value.value, gradient.l2_norm()});
        report.final_energy  = final_value.value;
        report.gradient_norm = final_value.feasible ?
                                 gradient.l2_norm() :
                                 std::numeric_limits<double>::infinity();
        VectorType step(last_point);
        step -= previous_point;
        report.max_step_over_dt = step.linfty_norm() / time_step;
        report.converged =
          final_value.feasible &&
          (convergence.gradient_converged(report.gradient_norm,
                                          report.initial_gradient_norm) ||
           convergence.step_converged(step.linfty_norm(), time_step));
        report.feasibility_cuts = infeasible_calls;
        if (report.converged)
          report.reason = "converged";
        else if (report.reason.empty())
          report.reason = failure_reason(final_value.feasible);
      }

    private:
      // Scaling: u in units of the body size, grad E in units of its size
      // at the initial guess, so that KINSOL's norms are dimensionless.
      void
      set_scaling()
      {
        u_scale =
          settings.physical_scaling ? 1.0 / convergence.length_scale : 1.0;
        f_scale =
          settings.physical_scaling ?
            1.0 / std::max(gradient.linfty_norm(), 1e-300) :
            1.0;
        disc.reinit_vector(u_scaling);
        disc.reinit_vector(f_scaling);
        u_scaling = u_scale;
        f_scaling = f_scale;
      }

      // KINSOL stops on max|D_F F| <= tol; |g|_2 <= sqrt(n) |g|_inf, so
      // this tolerance makes KINSOL's test imply the scene's gradient test.
      double
      gradient_target() const
      {
        double target = convergence.absolute_tolerance;
        if (convergence.test == "gradient")
          target = std::max(target, convergence.tolerance);
        else if (convergence.test == "relative_gradient")
          target = std::max(target, convergence.tolerance *
                                      report.initial_gradient_norm);
        return target;
      }

      // KINSOL's fixed-point test is on G(u) - u = -H0^{-1} grad E, a
      // displacement: scale it like u, and map the gradient target to a
      // step through the first step d0 = H0^{-1} g0 (in work; with a 0.1
      // margin, the common measure has the last word).
      bool
      start_fixed_point()
      {
        if (const int status = set_up_jacobian(u); status != 0)
          {
            report.reason = "KINSOL fixed point: the Hessian at the initial "
                            "guess could not be set up (" +
                            last_solver_message + ")";
            return false;
          }
        if (const int status = solve_linear(gradient, work); status != 0)
          {
            report.reason = "KINSOL fixed point: first solve failed (" +
                            last_solver_message + ")";
            return false;
          }
        fixed_point_ready = true;
        f_scaling         = u_scale;
        return true;
      }

      void
      connect_callbacks(Kinsol &kinsol)
      {
        kinsol.reinit_vector = [this](VectorType &v) {
          disc.reinit_vector(v);
        };
        kinsol.get_solution_scaling = [this]() -> VectorType & {
          return u_scaling;
        };
        kinsol.get_function_scaling = [this]() -> VectorType & {
          return f_scaling;
        };
        // Exceptions must not cross KINSOL's C frames: each callback catches.
        kinsol.residual = [this](const VectorType &x, VectorType &f) -> int {
          return without_exceptions([&]() { return residual(x, f); });
        };
        kinsol.setup_jacobian = [this](const VectorType &x,
                                       const VectorType &) -> int {
          return without_exceptions([&]() { return set_up_jacobian(x); });
        };
        kinsol.solve_with_jacobian =
          [this](const VectorType &rhs, VectorType &dst, const double) -> int {
          return without_exceptions([&]() { return solve_linear(rhs, dst); });
        };
        kinsol.iteration_function = [this](const VectorType &x,
                                           VectorType       &g) -> int {
          return without_exceptions([&]() { return fixed_point_map(x, g); });
        };
      }

      // grad E at x; an infeasible x is recoverable: KINSOL may shorten
      // the step.
      int
      residual(const VectorType &x, VectorType &g)
      {
        auto scope = time_section(timer, "assembly");
        const PotentialValue value =
          potential.evaluate(x, EvaluationLevel::gradient, &g);
        ++report.energy_evaluations;
        if (!value.feasible || !std::isfinite(g.l2_norm()))
          {
            ++infeasible_calls;
            return 1; // recoverable: KINSOL may shorten the step
          }
        previous_point = last_point;
        last_point     = x;
        // An iterate only if KINSOL then solves from it (line-search
        // trials are not): the history counts iterations, as Newton's.
        pending = {0, value.value, g.l2_norm()};
        pending_is_new = true;
        return 0;
      }

      // The Hessian at x and the linear solver's setup on it.
      int
      set_up_jacobian(const VectorType &x)
      {
        PotentialValue value;
        {
          auto scope = time_section(timer, "assembly");
          value      = potential.evaluate(x, EvaluationLevel::hessian, &work,
                                     &hessian, projection);
        }
        ++report.hessian_evaluations;
        if (!value.feasible)
          {
            ++infeasible_calls;
            return 1;
          }
        auto                    scope = time_section(timer, "linear setup");
        const LinearSolveReport r     = linear_solver.setup(hessian);
        return linear_outcome(r);
      }

      // The history row of an iterate, unless it repeats the last row
      // (the initial guess, whose row the start wrote).
      void
      record_iterate(const IterationRecord &record)
      {
        if (!report.history.empty() &&
            report.history.back().energy == record.energy &&
            report.history.back().gradient_norm == record.gradient_norm)
          return;
        report.history.push_back(record);
        report.history.back().iteration =
          static_cast<unsigned int>(report.history.size() - 1);
      }

      int
      solve_linear(const VectorType &rhs, VectorType &dst)
      {
        if (pending_is_new)
          record_iterate(pending);
        pending_is_new = false;
        auto                    scope = time_section(timer, "linear solve");
        const LinearSolveReport r     = linear_solver.solve(dst, rhs);
        report.linear_iterations += r.iterations;
        return linear_outcome(r);
      }

      // KINSOL's return code for a linear setup or solve: 1 (recoverable)
      // on failure, whose message the report keeps.
      int
      linear_outcome(const LinearSolveReport &r)
      {
        if (!r.success)
          {
            ++failed_solves;
            last_solver_message = r.message;
            return 1;
          }
        return 0;
      }

      // G(x) = x - H(u_0)^{-1} grad E(x): a fixed-point map whose fixed
      // points are the critical points of E.
      int
      fixed_point_map(const VectorType &x, VectorType &g)
      {
        if (!fixed_point_ready)
          {
            if (const int status = set_up_jacobian(u); status != 0)
              return status;
            fixed_point_ready = true;
          }
        VectorType grad;
        disc.reinit_vector(grad);
        if (const int status = residual(x, grad); status != 0)
          return status;
        if (const int status = solve_linear(grad, work); status != 0)
          return status;
        g = x;
        g -= work;
        return 0;
      }

      std::string
      failure_reason(const bool final_feasible) const
      {
        std::string reason = "KINSOL (" + settings.strategy +
                             ") stopped after " +
                             std::to_string(report.iterations) +
                             " iterations with |g| = " +
                             std::to_string(report.gradient_norm) +
                             " above the tolerance";
        if (!final_feasible)
          reason += "; its last state is infeasible (J <= 0, or a node "
                    "inside an obstacle)";
        if (infeasible_calls > 0)
          reason += "; " + std::to_string(infeasible_calls) +
                    " evaluations at infeasible states were refused";
        if (failed_solves > 0)
          reason += "; " + std::to_string(failed_solves) +
                    " linear solves failed (" + last_solver_message + ")";
        return reason;
      }

      const IncrementalPotential<dim> &potential;
      const Discretization<dim>       &disc;
      const KinsolParameters          &settings;
      const unsigned int               max_iterations;
      const HessianProjection          projection;
      const ConvergenceTest           &convergence;
      MatrixType                      &hessian;
      LinearSolver                    &linear_solver;
      dealii::TimerOutput             *timer;
      const VectorType                &u; // the initial guess
      VectorType                      &gradient;
      MinimizerReport                 &report;

      double     u_scale = 1.0, f_scale = 1.0;
      VectorType u_scaling, f_scaling;
      // State shared by the callbacks.
      unsigned int infeasible_calls = 0, failed_solves = 0;
      std::string  last_solver_message;
      // The last two points whose gradient KINSOL asked for: the last step.
      VectorType previous_point, last_point, work;
      bool       fixed_point_ready = false;
      // The last point KINSOL evaluated: an iterate if a solve follows.
      IterationRecord pending;
      bool            pending_is_new = false;
    };
  } // namespace

  template <int dim>
  KinsolMinimizer<dim>::KinsolMinimizer(
    const NonlinearSolverParameters &parameters_,
    const LinearSolverParameters    &linear_parameters,
    const ConvergenceTest           &convergence_,
    MultigridData                    multigrid,
    dealii::TimerOutput             *timer_)
    : parameters(parameters_)
    , convergence(convergence_)
    , linear_solver(linear_parameters,
                    std::move(multigrid),
                    matrix_kind_of(
                      hessian_projection_from_name(parameters_.hessian_projection)))
    , timer(timer_)
  {}

  template <int dim>
  MinimizerReport
  KinsolMinimizer<dim>::minimize(const IncrementalPotential<dim> &potential,
                                 VectorType                      &u,
                                 const double                     time_step)
  {
    const auto &disc = potential.discretization();
    if (!hessian_ready)
      {
        disc.reinit_matrix(hessian);
        hessian_ready = true;
      }

    MinimizerReport report;
    VectorType      gradient;
    disc.reinit_vector(gradient);
    if (!evaluate_start(potential, u, convergence, timer, gradient, report,
                        this->gradient_reference))
      return report;

    KinsolRun<dim> kinsol_run(potential, parameters, convergence, hessian,
                              linear_solver, timer, u, gradient, report);
    const std::optional<double> function_tolerance =
      kinsol_run.function_tolerance();
    if (!function_tolerance)
      return report;
    const VectorType solution = kinsol_run.run(*function_tolerance);
    kinsol_run.judge(solution, time_step);
    if (report.converged)
      u = solution;
    return report;
  }

  template class KinsolMinimizer<2>;
  template class KinsolMinimizer<3>;
} // namespace vbe
