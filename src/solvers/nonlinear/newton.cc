#include <vbe/solvers/nonlinear/newton.h>

#include <cmath>
#include <limits>
#include <optional>

namespace vbe
{
  namespace
  {
    std::optional<dealii::TimerOutput::Scope>
    time_section(dealii::TimerOutput *timer, const std::string &name)
    {
      if (timer == nullptr)
        return std::nullopt;
      return std::optional<dealii::TimerOutput::Scope>(std::in_place,
                                                       *timer,
                                                       name);
    }
  } // namespace

  template <int dim>
  NewtonMinimizer<dim>::NewtonMinimizer(
    const NonlinearSolverParameters &parameters_,
    const LinearSolverParameters    &linear_parameters,
    const ConvergenceTest           &convergence_,
    dealii::TimerOutput             *timer_)
    : parameters(parameters_)
    , convergence(convergence_)
    , linear_solver(linear_parameters)
    , timer(timer_)
  {}

  template <int dim>
  MinimizerReport
  NewtonMinimizer<dim>::minimize(const IncrementalPotential<dim> &potential,
                                 VectorType                      &u,
                                 const double                     time_step)
  {
    const auto &disc = potential.discretization();
    if (!hessian_ready)
      {
        disc.reinit_matrix(hessian);
        hessian_ready = true;
      }
    VectorType gradient, direction, trial, trial_gradient;
    disc.reinit_vector(gradient);
    disc.reinit_vector(direction);
    disc.reinit_vector(trial);
    disc.reinit_vector(trial_gradient);

    MinimizerReport report;
    PotentialValue  current;
    {
      auto scope = time_section(timer, "assembly");
      current    = potential.evaluate(u, EvaluationLevel::hessian, &gradient,
                                   &hessian);
    }
    ++report.energy_evaluations;
    ++report.hessian_evaluations;
    if (!current.feasible)
      {
        report.reason = "the initial guess is infeasible (J <= 0 at a "
                        "quadrature point of a model undefined there)";
        report.final_energy = current.value;
        return report;
      }
    report.initial_energy        = current.value;
    report.initial_gradient_norm = gradient.l2_norm();
    bool hessian_current         = true;

    for (unsigned int iteration = 0;; ++iteration)
      {
        const double gradient_norm = gradient.l2_norm();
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

        if (convergence.gradient_converged(gradient_norm,
                                           report.initial_gradient_norm) ||
            (iteration > 0 &&
             convergence.step_converged(report.history.back().max_step,
                                        time_step)))
          {
            report.converged = true;
            report.reason    = "converged";
            return report;
          }
        if (iteration == parameters.max_iterations)
          {
            report.reason = "no convergence in " +
                            std::to_string(parameters.max_iterations) +
                            " iterations (|g| = " +
                            std::to_string(gradient_norm) + ")";
            return report;
          }

        if (!hessian_current)
          {
            auto scope = time_section(timer, "assembly");
            current    = potential.evaluate(u, EvaluationLevel::hessian,
                                         &gradient, &hessian);
            ++report.hessian_evaluations;
          }

        // Newton direction, or the gradient direction where that fails.
        IterationRecord record;
        record.iteration = iteration + 1;
        bool newton_ok   = false;
        {
          auto scope = time_section(timer, "linear solve");
          LinearSolveReport solve = linear_solver.setup(hessian);
          if (solve.success)
            {
              VectorType rhs(gradient);
              rhs *= -1.0;
              direction = 0.0;
              solve     = linear_solver.solve(direction, rhs);
              record.linear_iterations = solve.iterations;
            }
          newton_ok = solve.success && std::isfinite(direction.l2_norm());
        }
        disc.homogeneous_constraints.distribute(direction);
        double slope = newton_ok ? gradient * direction : 0.0;
        if (!newton_ok || !(slope < 0.0))
          {
            // Scale -g to the Newton step's length when that is finite, so
            // that the line search starts at a sensible size.
            const double newton_length =
              newton_ok ? direction.l2_norm() : gradient_norm;
            direction.equ(-newton_length / gradient_norm, gradient);
            slope            = gradient * direction;
            record.direction = "gradient";
            ++report.gradient_fallbacks;
          }
        report.linear_iterations += record.linear_iterations;

        // Backtracking Armijo line search on E. Near the minimum the
        // predicted decrease c a g.dx drops below the round-off of E (a sum
        // of large terms that cancel), and E can no longer tell steps apart:
        // there a full step is accepted if E changed by no more than that
        // round-off and the gradient norm went down.
        double alpha    = 1.0;
        bool   accepted = false;
        PotentialValue trial_value;
        {
          auto scope = time_section(timer, "line search");
          double energy_scale = std::abs(current.value);
          for (const double t : current.term_values)
            energy_scale = std::max(energy_scale, std::abs(t));
          const double noise = 1e-10 * energy_scale;
          for (unsigned int k = 0; k <= parameters.max_backtracking_steps; ++k)
            {
              trial = u;
              trial.add(alpha, direction);
              // The full step is usually accepted: get its gradient too.
              const auto level =
                k == 0 ? EvaluationLevel::gradient : EvaluationLevel::value;
              trial_value = potential.evaluate(trial, level, &trial_gradient);
              ++report.energy_evaluations;
              if (!trial_value.feasible)
                {
                  alpha *= parameters.backtracking_factor;
                  continue;
                }
              const bool armijo =
                trial_value.value <=
                current.value + parameters.armijo_constant * alpha * slope;
              const bool within_noise =
                k == 0 && std::abs(trial_value.value - current.value) <= noise &&
                trial_gradient.l2_norm() < gradient_norm;
              if (armijo || within_noise)
                {
                  accepted = true;
                  if (k > 0)
                    potential.evaluate(trial, EvaluationLevel::gradient,
                                       &trial_gradient);
                  break;
                }
              alpha *= parameters.backtracking_factor;
            }
        }
        if (!accepted)
          {
            report.reason = "line search found no decrease in " +
                            std::to_string(parameters.max_backtracking_steps) +
                            " reductions (direction: " + record.direction + ")";
            return report;
          }

        record.step_length = alpha;
        record.max_step    = alpha * direction.linfty_norm();
        report.max_step_over_dt = record.max_step / time_step;
        report.history.push_back(record);
        u.swap(trial);
        gradient.swap(trial_gradient);
        current         = trial_value;
        hessian_current = false;
      }
  }

  template class NewtonMinimizer<2>;
  template class NewtonMinimizer<3>;
} // namespace vbe
