#pragma once

#include <vbe/fem/discretization.h>

namespace vbe
{
  /**
   * @brief What an integrator remembers at t_n: the state, and the parts
   * of the past that a multistep or acceleration-based scheme needs. Each
   * scheme uses its own part (IntegrationScheme::kept_history); the rest
   * stays empty. Owned vectors of the dof partition.
   */
  struct TimeHistory
  {
    VectorType u; // x_n - X
    VectorType v; // v_n
    /** One step back, x_{n-1} - X and v_{n-1} (BDF2). */
    VectorType u_previous, v_previous;
    /** M^{-1} f of the equation of motion at acceleration_time: a_n
     * (Newmark), a_{n-1/2} (the midpoint) or a_n of BDF2; it also gives
     * the second-order schemes' error estimates their x'''. */
    VectorType acceleration;
    double     time               = 0.0; // t_n
    double     previous_time_step = 0.0; // t_n - t_{n-1}; 0 before step 1
    double     acceleration_time  = 0.0;
    bool       has_acceleration   = false;
  };
} // namespace vbe
