#include <vbe/solvers/nonlinear/minimizer.h>

#include <algorithm>

#include <cmath>

namespace vbe
{
  bool
  ConvergenceTest::gradient_converged(const double gradient_norm,
                                      const double initial_gradient_norm) const
  {
    if (!std::isfinite(gradient_norm))
      return false;
    if (gradient_norm <= absolute_tolerance)
      return true;
    if (test == "gradient")
      return gradient_norm <= tolerance;
    if (test == "relative_gradient")
      return gradient_norm <= tolerance * initial_gradient_norm;
    return false;
  }

  double
  ConvergenceTest::gradient_target(const double initial_gradient_norm) const
  {
    if (test == "gradient")
      return std::max(absolute_tolerance, tolerance);
    if (test == "relative_gradient")
      return std::max(absolute_tolerance, tolerance * initial_gradient_norm);
    return absolute_tolerance;
  }

  bool
  ConvergenceTest::step_converged(const double max_step,
                                  const double time_step) const
  {
    return test == "step" && max_step / time_step <= tolerance * length_scale;
  }
  HessianProjection
  hessian_projection_from_name(const std::string &name)
  {
    if (name == "quadrature_point")
      return HessianProjection::quadrature_point;
    if (name == "element")
      return HessianProjection::element;
    return HessianProjection::none;
  }

  SymmetricMatrixKind
  matrix_kind_of(const HessianProjection projection)
  {
    return projection == HessianProjection::none ?
             SymmetricMatrixKind::indefinite :
             SymmetricMatrixKind::positive_definite;
  }

  template <int dim>
  std::optional<PotentialValue>
  evaluate_start(const IncrementalPotential<dim> &potential,
                 const VectorType                &u,
                 const ConvergenceTest           &convergence,
                 dealii::TimerOutput             *timer,
                 VectorType                      &gradient,
                 MinimizerReport                 &report,
                 const double                     gradient_reference)
  {
    PotentialValue start;
    {
      auto scope = time_section(timer, "assembly");
      start      = potential.evaluate(u, EvaluationLevel::gradient, &gradient);
    }
    ++report.energy_evaluations;
    report.final_energy = start.value;
    if (!start.feasible)
      {
        report.reason = "the initial guess is infeasible (J <= 0 at a "
                        "quadrature point of a model undefined there)";
        report.infeasible_start = true;
        return std::nullopt;
      }
    report.initial_energy        = start.value;
    report.gradient_norm         = gradient.l2_norm();
    report.initial_gradient_norm =
      std::max(report.gradient_norm, gradient_reference);
    report.history.push_back({0, start.value, report.gradient_norm});
    if (convergence.gradient_converged(report.gradient_norm,
                                       report.initial_gradient_norm))
      {
        report.converged = true;
        report.reason    = "converged";
        return std::nullopt;
      }
    return start;
  }

  template std::optional<PotentialValue>
  evaluate_start(const IncrementalPotential<2> &, const VectorType &,
                 const ConvergenceTest &, dealii::TimerOutput *, VectorType &,
                 MinimizerReport &, double);
  template std::optional<PotentialValue>
  evaluate_start(const IncrementalPotential<3> &, const VectorType &,
                 const ConvergenceTest &, dealii::TimerOutput *, VectorType &,
                 MinimizerReport &, double);

  std::optional<dealii::TimerOutput::Scope>
  time_section(dealii::TimerOutput *timer, const std::string &name)
  {
    if (timer == nullptr)
      return std::nullopt;
    return std::optional<dealii::TimerOutput::Scope>(std::in_place,
                                                     *timer,
                                                     name);
  }
} // namespace vbe
