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
    const auto &settings   = parameters.kinsol;
    const auto  projection = hessian_projection_from_name(parameters.hessian_projection);

    MinimizerReport report;
    VectorType      gradient;
    disc.reinit_vector(gradient);
    if (!evaluate_start(potential, u, convergence, timer, gradient, report))
      return report;

    // Scaling: u in units of the body size, grad E in units of its size at
    // the initial guess, so that KINSOL's norms are dimensionless.
    const double u_scale =
      settings.physical_scaling ? 1.0 / convergence.length_scale : 1.0;
    const double f_scale =
      settings.physical_scaling ?
        1.0 / std::max(gradient.linfty_norm(), 1e-300) :
        1.0;
    VectorType u_scaling, f_scaling;
    disc.reinit_vector(u_scaling);
    disc.reinit_vector(f_scaling);
    u_scaling = u_scale;
    f_scaling = f_scale;

    // KINSOL stops on max|D_F F| <= tol; |g|_2 <= sqrt(n) |g|_inf, so this
    // tolerance makes KINSOL's test imply the scene's gradient test.
    double target = convergence.absolute_tolerance;
    if (convergence.test == "gradient")
      target = std::max(target, convergence.tolerance);
    else if (convergence.test == "relative_gradient")
      target =
        std::max(target, convergence.tolerance * report.initial_gradient_norm);

    // State shared by the callbacks.
    unsigned int infeasible_calls = 0, failed_solves = 0;
    std::string  last_solver_message;
    VectorType   previous_point, last_point, work;
    disc.reinit_vector(previous_point);
    disc.reinit_vector(last_point);
    disc.reinit_vector(work);
    last_point = u;
    bool fixed_point_ready = false;

    const auto gradient_at = [&](const VectorType &x, VectorType &g) -> int {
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
      report.history.push_back({static_cast<unsigned int>(
                                  report.history.size()),
                                value.value, g.l2_norm()});
      return 0;
    };
    const auto setup = [&](const VectorType &x) -> int {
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
      if (!r.success)
        {
          ++failed_solves;
          last_solver_message = r.message;
          return 1;
        }
      return 0;
    };
    const auto solve = [&](const VectorType &rhs, VectorType &dst) -> int {
      auto                    scope = time_section(timer, "linear solve");
      const LinearSolveReport r     = linear_solver.solve(dst, rhs);
      report.linear_iterations += r.iterations;
      if (!r.success)
        {
          ++failed_solves;
          last_solver_message = r.message;
          return 1;
        }
      return 0;
    };

    const double n_dofs = static_cast<double>(disc.dof_handler.n_dofs());
    double function_tolerance = target / std::sqrt(n_dofs) * f_scale;
    const bool fixed_point = settings.strategy == "fixed_point";
    if (fixed_point)
      {
        // KINSOL's fixed-point test is on G(u) - u = -H0^{-1} grad E, a
        // displacement: scale it like u, and map the gradient target to a
        // step through the first step d0 = H0^{-1} g0 (with a 0.1 margin;
        // the common measure below has the last word).
        if (const int status = setup(u); status != 0)
          {
            report.reason = "KINSOL fixed point: the Hessian at the initial "
                            "guess could not be set up (" +
                            last_solver_message + ")";
            return report;
          }
        if (const int status = solve(gradient, work); status != 0)
          {
            report.reason = "KINSOL fixed point: first solve failed (" +
                            last_solver_message + ")";
            return report;
          }
        fixed_point_ready = true;
        f_scaling         = u_scale;
        const double step_per_force =
          work.linfty_norm() / report.initial_gradient_norm;
        function_tolerance = 0.1 * target * step_per_force * u_scale;
      }
    if (settings.function_tolerance > 0)
      function_tolerance = settings.function_tolerance;

    typename Kinsol::AdditionalData data(strategy_from_name(settings.strategy),
                                         parameters.max_iterations,
                                         function_tolerance,
                                         settings.step_tolerance,
                                         false,
                                         settings.maximum_setup_calls,
                                         settings.maximum_newton_step,
                                         0.0,
                                         settings.maximum_beta_failures,
                                         settings.anderson_subspace);
    Kinsol kinsol(data, disc.communicator());

    kinsol.reinit_vector = [&](VectorType &v) { disc.reinit_vector(v); };
    kinsol.get_solution_scaling = [&]() -> VectorType & { return u_scaling; };
    kinsol.get_function_scaling = [&]() -> VectorType & { return f_scaling; };
    // Exceptions must not cross KINSOL's C frames: each callback catches.
    kinsol.residual = [&](const VectorType &x, VectorType &f) -> int {
      try
        {
          return gradient_at(x, f);
        }
      catch (...)
        {
          return -1;
        }
    };
    kinsol.setup_jacobian = [&](const VectorType &x, const VectorType &) -> int {
      try
        {
          return setup(x);
        }
      catch (...)
        {
          return -1;
        }
    };
    kinsol.solve_with_jacobian =
      [&](const VectorType &rhs, VectorType &dst, const double) -> int {
      try
        {
          return solve(rhs, dst);
        }
      catch (...)
        {
          return -1;
        }
    };
    // G(x) = x - H(u_0)^{-1} grad E(x): a fixed-point map whose fixed
    // points are the critical points of E.
    kinsol.iteration_function = [&](const VectorType &x, VectorType &g) -> int {
      try
        {
          if (!fixed_point_ready)
            {
              if (const int status = setup(u); status != 0)
                return status;
              fixed_point_ready = true;
            }
          VectorType grad;
          disc.reinit_vector(grad);
          if (const int status = gradient_at(x, grad); status != 0)
            return status;
          if (const int status = solve(grad, work); status != 0)
            return status;
          g = x;
          g -= work;
          return 0;
        }
      catch (...)
        {
          return -1;
        }
    };

    VectorType solution(u);
    try
      {
        report.iterations = kinsol.solve(solution);
      }
    catch (const std::exception &e)
      {
        report.reason = std::string("KINSOL failed: ") + e.what();
      }

    // Judge by the common measure, never by KINSOL's own verdict.
    PotentialValue final_value;
    {
      auto scope  = time_section(timer, "assembly");
      final_value = potential.evaluate(solution, EvaluationLevel::gradient,
                                       &gradient);
    }
    ++report.energy_evaluations;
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
      {
        u             = solution;
        report.reason = "converged";
      }
    else if (report.reason.empty())
      {
        report.reason = "KINSOL (" + settings.strategy + ") stopped after " +
                        std::to_string(report.iterations) +
                        " iterations with |g| = " +
                        std::to_string(report.gradient_norm) +
                        " above the tolerance";
        if (!final_value.feasible)
          report.reason += "; its last state is infeasible (J <= 0, or a node inside an obstacle)";
        if (infeasible_calls > 0)
          report.reason += "; " + std::to_string(infeasible_calls) +
                           " evaluations at infeasible states were refused";
        if (failed_solves > 0)
          report.reason += "; " + std::to_string(failed_solves) +
                           " linear solves failed (" + last_solver_message + ")";
      }
    return report;
  }

  template class KinsolMinimizer<2>;
  template class KinsolMinimizer<3>;
} // namespace vbe
