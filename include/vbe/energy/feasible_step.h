#pragma once

#include <deal.II/base/tensor.h>

namespace vbe
{
  /**
   * @brief The smallest a > 0 with det(F + a dF) = 0, or infinity if J
   * stays positive along the whole ray (requires det F > 0).
   *
   * det(F + a dF) = det F * prod_i (1 + a lambda_i) with lambda_i the
   * eigenvalues of F^{-1} dF, so the roots are a = -1/lambda_i for the real
   * negative eigenvalues.
   */
  template <int dim>
  double
  step_to_zero_jacobian(const dealii::Tensor<2, dim> &F,
                        const dealii::Tensor<2, dim> &dF);

  /**
   * step_to_zero_jacobian() where it is below @p limit, infinity where it
   * is not. Cheaper: det(I + a B) = 1 + c_1 a + c_2 a^2 (+ c_3 a^3), B =
   * F^{-1} dF, stays positive on [0, limit] when 1 - sum |c_k| limit^k > 0,
   * and then no eigenvalue problem is solved (the usual case for a Newton
   * step, where only a cut below 1 matters).
   */
  template <int dim>
  double
  step_to_zero_jacobian_below(const dealii::Tensor<2, dim> &F,
                              const dealii::Tensor<2, dim> &dF,
                              double                        limit);
} // namespace vbe
