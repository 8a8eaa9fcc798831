#pragma once

#include <vbe/energy/contact_parameters.h>

#include <array>

namespace vbe
{
  /**
   * IPC's log barrier (Li et al. 2020) and the rules for its two constants,
   * one definition for every contact term (rigid obstacles and, later,
   * pairs of surface primitives):
   *
   * - b(d) = -(d - d_hat)^2 ln(d / d_hat) for 0 < d < d_hat, 0 beyond:
   *   C2 at d_hat, +infinity as d -> 0;
   * - d_hat: `Contact/Barrier distance`, or 1e-3 of the body size (the
   *   diagonal of its bounding box), as in IPC;
   * - kappa: `Contact/Barrier stiffness`, or the largest Young's modulus
   *   over the mean face size (sqrt of the face area in 3D), so that the
   *   barrier's pressure is of the material's scale; with `Adaptive
   *   stiffness` doubled after a step whose smallest distance is below
   *   0.1 d_hat and still falling, up to 1000 times its start.
   */

  /** b(d), b'(d) and b''(d); zero for d >= d_hat. */
  std::array<double, 3>
  log_barrier(double d, double d_hat);

  /** d_hat of @p parameters for a body of size @p body_size. */
  double
  barrier_distance(const ContactParameters &parameters, double body_size);

  /** kappa and its adaptation: the state a checkpoint saves. */
  class BarrierStiffness
  {
  public:
    BarrierStiffness(const ContactParameters &parameters,
                     double                   stiffest_modulus,
                     double                   mean_face_size);

    double
    value() const
    {
      return kappa;
    }

    /** IPC's update after an accepted step with @p min_distance. */
    void
    adapt(double min_distance, double d_hat);

    /** The previous accepted step's smallest distance (-1: none yet). */
    double
    previous_min_distance() const
    {
      return last_min_distance;
    }

    /** From a checkpoint. */
    void
    restore(double kappa, double previous_min_distance);

  private:
    bool   adaptive;
    double kappa;
    double initial_kappa;
    double last_min_distance = -1.0;
  };
} // namespace vbe
