#include <vbe/energy/feasible_step.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

namespace vbe
{
  template <int dim>
  double
  step_to_zero_jacobian(const dealii::Tensor<2, dim> &F,
                        const dealii::Tensor<2, dim> &dF)
  {
    const dealii::Tensor<2, dim>        B = dealii::invert(F) * dF;
    Eigen::Matrix<double, dim, dim>     matrix;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        matrix(i, j) = B[i][j];
    const Eigen::EigenSolver<Eigen::Matrix<double, dim, dim>> solver(matrix,
                                                                     false);
    double step = std::numeric_limits<double>::infinity();
    const double scale = std::max(matrix.norm(), 1e-300);
    for (unsigned int i = 0; i < dim; ++i)
      {
        const auto lambda = solver.eigenvalues()(i);
        // A complex pair has no real root; a tiny imaginary part is
        // round-off of a real double eigenvalue.
        if (std::abs(lambda.imag()) <= 1e-12 * scale && lambda.real() < 0)
          step = std::min(step, -1.0 / lambda.real());
      }
    return step;
  }

  template double
  step_to_zero_jacobian<2>(const dealii::Tensor<2, 2> &,
                           const dealii::Tensor<2, 2> &);
  template double
  step_to_zero_jacobian<3>(const dealii::Tensor<2, 3> &,
                           const dealii::Tensor<2, 3> &);
} // namespace vbe
