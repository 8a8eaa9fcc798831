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
} // namespace vbe
