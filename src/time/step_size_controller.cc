#include <vbe/time/step_size_controller.h>

#include <algorithm>
#include <cmath>

namespace vbe
{
  namespace
  {
    constexpr double safety     = 0.9;
    constexpr double min_factor = 0.2;
    // Below this ratio the error is round-off or zero (a body at rest):
    // it says nothing about the step.
    constexpr double smallest_ratio = 1e-10;
  } // namespace

  StepSizeController::StepSizeController(const double tolerance_,
                                         const double max_factor_)
    : tolerance(tolerance_)
    , max_factor(max_factor_)
  {}

  double
  StepSizeController::after_accepted(const double       dt,
                                     const double       error,
                                     const unsigned int k)
  {
    const double r = std::max(error / tolerance, smallest_ratio);
    double       factor =
      safety * std::pow(r, -0.7 / k) * std::pow(last_ratio, 0.4 / k);
    factor = std::clamp(factor, min_factor, max_factor);
    if (just_rejected)
      factor = std::min(factor, 1.0);
    just_rejected = false;
    last_ratio    = r;
    return dt * factor;
  }

  double
  StepSizeController::after_rejected(const double       dt,
                                     const double       error,
                                     const unsigned int k)
  {
    just_rejected = true;
    const double r = error / tolerance;
    return dt * std::clamp(safety * std::pow(r, -1.0 / k), min_factor, 1.0);
  }
} // namespace vbe
