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
} // namespace vbe
