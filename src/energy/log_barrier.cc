#include <vbe/energy/log_barrier.h>

#include <algorithm>
#include <cmath>

namespace vbe
{
  std::array<double, 3>
  log_barrier(const double d, const double d_hat)
  {
    if (d >= d_hat)
      return {{0.0, 0.0, 0.0}};
    const double g = d - d_hat, l = std::log(d / d_hat);
    return {{-g * g * l, -2.0 * g * l - g * g / d,
             -2.0 * l - 4.0 * g / d + g * g / (d * d)}};
  }

  double
  barrier_distance(const ContactParameters &parameters, const double body_size)
  {
    return parameters.barrier_distance > 0 ? parameters.barrier_distance :
                                             1e-3 * body_size;
  }

  BarrierStiffness::BarrierStiffness(const ContactParameters &parameters,
                                     const double stiffest_modulus,
                                     const double mean_face_size)
    : adaptive(parameters.adaptive_stiffness)
    , kappa(parameters.barrier_stiffness > 0 ?
              parameters.barrier_stiffness :
              stiffest_modulus / std::max(mean_face_size, 1e-300))
    , initial_kappa(kappa)
  {}

  void
  BarrierStiffness::adapt(const double min_distance, const double d_hat)
  {
    if (adaptive && min_distance >= 0 && min_distance < 0.1 * d_hat &&
        last_min_distance >= 0 && min_distance < last_min_distance &&
        kappa < 1000.0 * initial_kappa)
      kappa *= 2.0;
    last_min_distance = min_distance;
  }

  void
  BarrierStiffness::restore(const double kappa_,
                            const double previous_min_distance)
  {
    kappa             = kappa_;
    last_min_distance = previous_min_distance;
  }
} // namespace vbe
