#pragma once

namespace vbe
{
  /**
   * @brief IPC's C1 smoothing of the slip's norm y in the friction
   * potential mu lambda f0(y) (Li et al. 2020, section 5), with the
   * quantities its gradient and Hessian are made of; one definition for the
   * friction against obstacles and between surfaces.
   *
   *   f0(y) = y                                   for y >= eps,
   *   f0(y) = -y^3 / (3 eps^2) + y^2 / eps + eps / 3   below,
   *
   * f1 = f0' (1 from eps on, -y^2/eps^2 + 2 y/eps below: the fraction of
   * mu lambda the slip mobilizes). For a slip vector s with y = |s| in the
   * tangent plane P, d f0 / ds = (f1 / y) s and d^2 f0 / ds^2 =
   * (f1 / y) P + h s s^T with h = (f1 / y)' / y; its eigenvalues are
   * f1 / y (across s) and f1'(y) (along s), both >= 0: 1/y and 0 above eps,
   * 2/eps - y/eps^2 and 2/eps - 2y/eps^2 below. So the lagged friction's
   * Hessian is positive semi-definite without a projection.
   */
  struct SmoothedNorm
  {
    double f0;
    double f1;
    double f1_over_y; // finite at y = 0: 2 / eps
    double h;         // (f1 / y)' / y; 0 at y = 0 (multiplies s s^T)
  };

  inline SmoothedNorm
  smoothed_norm(const double y, const double eps)
  {
    if (y >= eps)
      return {y, 1.0, 1.0 / y, -1.0 / (y * y * y)};
    return {-y * y * y / (3 * eps * eps) + y * y / eps + eps / 3,
            -y * y / (eps * eps) + 2 * y / eps,
            2.0 / eps - y / (eps * eps),
            y > 0 ? -1.0 / (eps * eps * y) : 0.0};
  }
} // namespace vbe
