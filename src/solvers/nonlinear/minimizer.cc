#include <vbe/solvers/nonlinear/minimizer.h>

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
