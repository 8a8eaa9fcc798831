#include <vbe/solvers/nonlinear/rol_minimizer.h>
#include <vbe/solvers/nonlinear/rol_objective.h>

#include <deal.II/base/mpi.h>

#include <ROL_StatusTest.hpp>
#include <ROL_TypeU_LineSearchAlgorithm.hpp>
#include <ROL_TypeU_TrustRegionAlgorithm.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace vbe
{
  namespace
  {
    constexpr double infinity = std::numeric_limits<double>::infinity();

    /**
     * Backtracking on f with Newton's rule where f's round-off hides the
     * decrease: Armijo's condition, or, when f(x + a s) - f(x) lies within
     * the round-off band of f, a drop of |grad f| (by half for the full
     * step). ROL's own backtracking needs Armijo alone, which near the
     * minimizer compares noise with noise (doc/solvers.md measures both).
     */
    template <int dim>
    class RoundoffBacktracking : public ROL::LineSearch_U<double>
    {
    public:
      RoundoffBacktracking(ROL::ParameterList            &list,
                           const PotentialObjective<dim> &objective,
                           const NonlinearSolverParameters &parameters)
        : ROL::LineSearch_U<double>(list)
        , objective(objective)
        , parameters(parameters)
      {}

      void
      initialize(const ROL::Vector<double> &x,
                 const ROL::Vector<double> &g) override
      {
        ROL::LineSearch_U<double>::initialize(x, g);
        trial    = x.clone();
        gradient = g.clone();
      }

      void
      run(double &alpha, double &fval, int &ls_neval, int &ls_ngrad,
          const double &gs, const ROL::Vector<double> &s,
          const ROL::Vector<double> &x, ROL::Objective<double> &obj) override
      {
        double tol = std::sqrt(ROL::ROL_EPSILON<double>());
        ls_neval   = 0;
        ls_ngrad   = 0;
        const double f0    = fval;
        const double noise = objective.accepted_noise();
        obj.gradient(*gradient, x, tol); // the cached one at x
        const double g0 = gradient->norm();
        alpha           = 1.0;
        for (unsigned int k = 0; k <= parameters.max_backtracking_steps;
             ++k, alpha *= parameters.backtracking_factor)
          {
            trial->set(x);
            trial->axpy(alpha, s);
            obj.update(*trial, ROL::UpdateType::Trial);
            fval = obj.value(*trial, tol);
            ++ls_neval;
            if (!std::isfinite(fval))
              continue;
            if (fval <= f0 + parameters.armijo_constant * alpha * gs)
              return;
            if (fval - f0 <= noise)
              {
                obj.gradient(*gradient, *trial, tol);
                ++ls_ngrad;
                const double g = gradient->norm();
                if (g <= (k == 0 ? 0.5 : 1.0) * g0 && !(k > 0 && g >= g0))
                  return;
              }
          }
        alpha = 0.0; // no step: the status test reports the failure
        fval  = f0;
      }

    private:
      const PotentialObjective<dim>   &objective;
      const NonlinearSolverParameters &parameters;
      ROL::Ptr<ROL::Vector<double>>    trial, gradient;
    };

    /** The scene's convergence test as ROL's stopping rule. */
    template <int dim>
    class CommonStatusTest : public ROL::StatusTest<double>
    {
    public:
      CommonStatusTest(const ConvergenceTest         &convergence,
                       PotentialObjective<dim>       &objective,
                       const double                   scale,
                       const double                   initial_gradient_norm,
                       const double                   time_step,
                       const unsigned int             max_iterations,
                       const bool                     newton_type,
                       const bool                     trust_region,
                       const unsigned int             line_search_limit)
        : convergence(convergence)
        , objective(objective)
        , scale(scale)
        , initial_gradient_norm(initial_gradient_norm)
        , time_step(time_step)
        , max_iterations(max_iterations)
        , newton_type(newton_type)
        , trust_region(trust_region)
        , line_search_limit(line_search_limit)
      {}

      // true: go on.
      bool
      check(ROL::AlgorithmState<double> &state) override
      {
        const double g = state.gnorm * scale;
        const bool   stepped = objective.counts.accepted_steps > 0;
        if (!std::isfinite(g))
          return stop("the gradient is not finite");
        if (convergence.gradient_converged(g, initial_gradient_norm) ||
            (stepped &&
             convergence.step_converged(objective.last_step, time_step)))
          return stop("converged", true);
        // The Type-U algorithms (the only ones run here) pass their own
        // state, whose searchSize is the radius or the line-search step.
        const auto &typed =
          static_cast<const ROL::TypeU::AlgorithmState<double> &>(state);
        if (!trust_region && objective.counts.accepted_steps > accepted_seen)
          objective.set_step_length(typed.searchSize);
        accepted_seen = objective.counts.accepted_steps;
        // ROL takes no step (length 0) when its line search runs out of
        // evaluations.
        if (!trust_region && stepped && typed.searchSize == 0)
          return stop("the line search found no decrease in " +
                      std::to_string(line_search_limit) + " evaluations");
        // As in Newton: a Newton-type correction at the round-off of the
        // coordinates is the minimizer to machine precision.
        const double roundoff =
          1e-13 * std::max(convergence.length_scale,
                           objective.accepted_point().linfty_norm());
        if (newton_type && stepped && objective.last_step > 0 &&
            objective.last_step <= roundoff)
          return stop("converged (step at round-off)", true);
        if (state.iter >= static_cast<int>(max_iterations))
          return stop("no convergence in " + std::to_string(max_iterations) +
                      " iterations (|g| = " + std::to_string(g) + ")");
        // The radius is in ROL's trust-region norm (the preconditioner's
        // for truncated CG): judged against the first trial step's length.
        if (first_step == 0 && state.iter > 0 && std::isfinite(state.snorm))
          first_step = state.snorm;
        if (trust_region && typed.searchSize < 1e-12 * first_step)
          return stop("the trust-region radius fell below 1e-12 of the "
                      "first trial step");
        return true;
      }

      bool        converged = false;
      std::string reason    = "ROL stopped";

    private:
      bool
      stop(const std::string &why, const bool success = false)
      {
        reason    = why;
        converged = success;
        return false;
      }

      const ConvergenceTest         &convergence;
      PotentialObjective<dim>       &objective;
      const double                   scale, initial_gradient_norm, time_step;
      const unsigned int             max_iterations;
      const bool                     newton_type, trust_region;
      unsigned int                   accepted_seen = 0;
      double                         first_step    = 0.0;
      const unsigned int             line_search_limit;
    };

    /** ROL's parameter list for @p settings. */
    ROL::ParameterList
    rol_parameter_list(const NonlinearSolverParameters &parameters)
    {
      const RolParameters &settings = parameters.rol;
      ROL::ParameterList   list;
      auto &general = list.sublist("General");
      general.set("Output Level", static_cast<int>(settings.output_level));
      auto &krylov = general.sublist("Krylov");
      krylov.set("Type", std::string("Conjugate Gradients"));
      // ROL stops its CG at min(absolute, relative |r_0|): purely relative.
      krylov.set("Absolute Tolerance", std::numeric_limits<double>::max());
      krylov.set("Relative Tolerance", settings.krylov_tolerance);
      krylov.set("Iteration Limit", static_cast<int>(settings.krylov_iterations));
      auto &secant = general.sublist("Secant");
      secant.set("Type", std::string("Limited-Memory BFGS"));
      secant.set("Maximum Storage", static_cast<int>(settings.lbfgs_memory));

      auto &region = list.sublist("Step").sublist("Trust Region");
      region.set("Subproblem Solver", settings.rol_subproblem_name());
      // ROL's own estimate from the Cauchy point falls back to |grad f| on
      // the scaled f (measured: 13 iterations instead of 3 near
      // incompressibility), so the scene sets it; 0: unbounded.
      region.set("Initial Radius", settings.initial_radius > 0 ?
                                     settings.initial_radius :
                                     std::numeric_limits<double>::max());
      region.set("Maximum Radius", settings.maximum_radius > 0 ?
                                     settings.maximum_radius :
                                     infinity);

      auto &search = list.sublist("Step").sublist("Line Search");
      search.set("Function Evaluation Limit",
                 static_cast<int>(parameters.max_backtracking_steps));
      search.set("Sufficient Decrease Tolerance", parameters.armijo_constant);
      search.sublist("Descent Method").set("Type", settings.rol_direction_name());
      auto &method = search.sublist("Line-Search Method");
      method.set("Type", settings.rol_line_search_name());
      method.set("Backtracking Rate", parameters.backtracking_factor);
      search.sublist("Curvature Condition")
        .set("Type", std::string("Null Curvature Condition"));
      return list;
    }

    std::string
    method_name(const RolParameters &settings)
    {
      return settings.step == "trust_region" ?
               "trust region (" + settings.subproblem + ")" :
               "line search (" + settings.direction + ")";
    }

    /**
     * The scene's convergence test as ROL's stopping rule for @p objective;
     * the round-off test applies to Newton-type steps only.
     */
    template <int dim>
    Teuchos::RCP<CommonStatusTest<dim>>
    make_status_test(const NonlinearSolverParameters &parameters,
                     const ConvergenceTest           &convergence,
                     PotentialObjective<dim>         &objective,
                     const double                     scale,
                     const double                     initial_gradient_norm,
                     const double                     time_step)
    {
      const RolParameters &settings = parameters.rol;
      const bool newton_type = settings.step == "trust_region" ?
                                 settings.subproblem != "cauchy_point" :
                                 settings.direction == "newton" ||
                                   settings.direction == "newton_krylov";
      return Teuchos::rcp(new CommonStatusTest<dim>(
        convergence, objective, scale, initial_gradient_norm, time_step,
        parameters.max_iterations, newton_type, settings.step == "trust_region",
        parameters.max_backtracking_steps));
    }

    /** ROL's trust-region or line-search algorithm on @p list. */
    template <int dim>
    std::unique_ptr<ROL::TypeU::Algorithm<double>>
    make_algorithm(ROL::ParameterList              &list,
                   const PotentialObjective<dim>   &objective,
                   const NonlinearSolverParameters &parameters)
    {
      const RolParameters &settings = parameters.rol;
      std::unique_ptr<ROL::TypeU::Algorithm<double>> algorithm;
      if (settings.step == "trust_region")
        algorithm =
          std::make_unique<ROL::TypeU::TrustRegionAlgorithm<double>>(list);
      else if (settings.line_search == "roundoff_backtracking")
        algorithm = std::make_unique<ROL::TypeU::LineSearchAlgorithm<double>>(
          list, ROL::nullPtr,
          Teuchos::rcp(
            new RoundoffBacktracking<dim>(list, objective, parameters)));
      else
        algorithm =
          std::make_unique<ROL::TypeU::LineSearchAlgorithm<double>>(list);
      return algorithm;
    }

    /** How ROL's run ended. */
    struct RolOutcome
    {
      std::string failure;        // an exception's message; empty: none
      int         iterations = 0; // ROL's own count
    };

    /** ROL from @p u on @p objective, stopped by @p status. */
    template <int dim>
    RolOutcome
    run_rol(const NonlinearSolverParameters           &parameters,
            PotentialObjective<dim>                   &objective,
            const Teuchos::RCP<CommonStatusTest<dim>> &status,
            const VectorType                          &u,
            const MPI_Comm                             comm)
    {
      const RolParameters &settings = parameters.rol;
      ROL::ParameterList   list     = rol_parameter_list(parameters);
      RolVector x(Teuchos::rcp(new VectorType(u)));
      const auto g = x.clone();
      const bool talk =
        settings.output_level > 0 &&
        dealii::Utilities::MPI::this_mpi_process(comm) == 0;
      std::ostream silent(nullptr);
      std::ostream &out = talk ? std::cout : silent;
      RolOutcome outcome;
      try
        {
          const auto algorithm = make_algorithm(list, objective, parameters);
          algorithm->setStatusTest(status, false);
          algorithm->run(x, *g, objective, out);
          outcome.iterations = algorithm->getState()->iter;
        }
      catch (const std::exception &e)
        {
          outcome.failure = e.what();
        }
      return outcome;
    }

    /** What @p objective counted, and its history, into @p report. */
    template <int dim>
    void
    add_counts(const PotentialObjective<dim> &objective,
               const int                      rol_iterations,
               MinimizerReport               &report)
    {
      const ObjectiveCounts &counts = objective.counts;
      report.energy_evaluations += counts.energy_evaluations;
      report.hessian_evaluations = counts.hessian_evaluations;
      report.linear_iterations =
        counts.hessian_products + counts.solver_iterations;
      report.feasibility_cuts    = counts.infeasible_trials;
      report.projected_fallbacks = counts.projected_fallbacks;
      report.iterations          = static_cast<unsigned int>(
        std::max(rol_iterations, static_cast<int>(counts.accepted_steps)));
      for (const auto &record : objective.history)
        report.history.push_back(record);
    }

    /** The report's reason: the status test's for a converged run, else
     * what stopped ROL and what the trial points did. */
    template <int dim>
    std::string
    reason_of(const MinimizerReport       &report,
              const CommonStatusTest<dim> &status,
              const RolOutcome            &outcome,
              const RolParameters         &settings)
    {
      if (report.converged)
        return status.reason == "ROL stopped" ? "converged" : status.reason;
      std::string reason = "ROL " + method_name(settings) + ": ";
      reason += outcome.failure.empty() ? status.reason : outcome.failure;
      if (reason.find(" iterations") == std::string::npos)
        reason += " after " + std::to_string(report.iterations) + " iterations";
      if (report.feasibility_cuts > 0)
        reason += "; " + std::to_string(report.feasibility_cuts) +
                  " trial points were infeasible (J <= 0 or an "
                  "obstacle on the way) and refused";
      return reason;
    }
  } // namespace

  template <int dim>
  RolMinimizer<dim>::RolMinimizer(const NonlinearSolverParameters &parameters_,
                                  const LinearSolverParameters &linear_parameters,
                                  const ConvergenceTest        &convergence_,
                                  MultigridData                 multigrid,
                                  dealii::TimerOutput          *timer_)
    : parameters(parameters_)
    , convergence(convergence_)
    , linear_solver(linear_parameters,
                    std::move(multigrid),
                    parameters_.rol.solver_matrix == "projected" ?
                      SymmetricMatrixKind::positive_definite :
                      matrix_kind_of(hessian_projection_from_name(
                        parameters_.hessian_projection)))
    , timer(timer_)
  {}

  template <int dim>
  MinimizerReport
  RolMinimizer<dim>::minimize(const IncrementalPotential<dim> &potential,
                              VectorType                      &u,
                              const double                     time_step)
  {
    const auto &disc = potential.discretization();
    const auto  projection =
      hessian_projection_from_name(parameters.hessian_projection);
    const bool projected_solver_matrix =
      parameters.rol.solver_matrix == "projected" &&
      projection == HessianProjection::none;
    if (!matrices_ready)
      {
        disc.reinit_matrix(hessian);
        matrices_ready = true;
      }

    MinimizerReport report;
    VectorType      gradient;
    disc.reinit_vector(gradient);
    const std::optional<PotentialValue> start_value =
      evaluate_start(potential, u, convergence, timer, gradient, report,
                     this->gradient_reference);
    if (!report.history.empty())
      report.history.back().direction = method_name(parameters.rol);
    if (!start_value)
      return report;
    const PotentialValue &start = *start_value;

    const double scale = std::max(start.magnitude, 1e-300);
    const typename PotentialObjective<dim>::Setup setup{
      &potential,      projection,
      projected_solver_matrix, &hessian,
      &solver_matrix,  &solver_matrix_ready,
      &linear_solver,  parameters.rol.krylov_tolerance,
      method_name(parameters.rol), timer};
    PotentialObjective<dim> objective(setup, u, start, gradient, scale);
    const auto status = make_status_test(parameters, convergence, objective,
                                         scale, report.initial_gradient_norm,
                                         time_step);
    const RolOutcome outcome =
      run_rol(parameters, objective, status, u, disc.communicator());

    // Judge the last accepted iterate by the common measure.
    const VectorType &result = objective.accepted_point();
    PotentialValue    final_value;
    if (!objective.gradient_at(result, final_value, gradient))
      {
        auto scope  = time_section(timer, "assembly");
        final_value = potential.evaluate(result, EvaluationLevel::gradient,
                                         &gradient);
        ++report.energy_evaluations;
      }
    add_counts(objective, outcome.iterations, report);
    report.final_energy  = final_value.value;
    report.gradient_norm = final_value.feasible ? gradient.l2_norm() : infinity;
    report.max_step_over_dt = objective.last_step / time_step;
    // The status test's verdict (step and round-off tests) or the
    // gradient test at the result.
    report.converged =
      final_value.feasible && outcome.failure.empty() &&
      (status->converged ||
       convergence.gradient_converged(report.gradient_norm,
                                      report.initial_gradient_norm));
    if (report.converged)
      u = result;
    report.reason = reason_of(report, *status, outcome, parameters.rol);
    return report;
  }

  template class RolMinimizer<2>;
  template class RolMinimizer<3>;
} // namespace vbe
