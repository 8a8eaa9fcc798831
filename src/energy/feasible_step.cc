#include <vbe/energy/feasible_step.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

namespace vbe
{
  namespace
  {
    // The smallest a > 0 with det(I + a B) = 0: -1/lambda over the real
    // negative eigenvalues lambda of B = F^{-1} dF.
    template <int dim>
    double
    step_from_relative_increment(const dealii::Tensor<2, dim> &B)
    {
      Eigen::Matrix<double, dim, dim> matrix;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = 0; j < dim; ++j)
          matrix(i, j) = B[i][j];
      const Eigen::EigenSolver<Eigen::Matrix<double, dim, dim>> solver(matrix,
                                                                       false);
      double       step  = std::numeric_limits<double>::infinity();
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
  } // namespace

  template <int dim>
  double
  step_to_zero_jacobian(const dealii::Tensor<2, dim> &F,
                        const dealii::Tensor<2, dim> &dF)
  {
    return step_from_relative_increment<dim>(dealii::invert(F) * dF);
  }

  template <int dim>
  double
  step_to_zero_jacobian_below(const dealii::Tensor<2, dim> &F,
                              const dealii::Tensor<2, dim> &dF,
                              const double                  limit)
  {
    const dealii::Tensor<2, dim> B     = dealii::invert(F) * dF;
    const double                 trace = dealii::trace(B);
    // Coefficients of det(I + a B): the invariants of B.
    double bound = 1.0 - std::abs(trace) * limit;
    if (dim == 2)
      bound -= std::abs(dealii::determinant(B)) * limit * limit;
    else
      bound -= std::abs(0.5 * (trace * trace - dealii::trace(B * B))) * limit *
                 limit +
               std::abs(dealii::determinant(B)) * limit * limit * limit;
    if (bound > 0)
      return std::numeric_limits<double>::infinity();
    const double step = step_from_relative_increment<dim>(B);
    return step < limit ? step : std::numeric_limits<double>::infinity();
  }

  template double
  step_to_zero_jacobian_below<2>(const dealii::Tensor<2, 2> &,
                                 const dealii::Tensor<2, 2> &,
                                 double);
  template double
  step_to_zero_jacobian_below<3>(const dealii::Tensor<2, 3> &,
                                 const dealii::Tensor<2, 3> &,
                                 double);

  template double
  step_to_zero_jacobian<2>(const dealii::Tensor<2, 2> &,
                           const dealii::Tensor<2, 2> &);
  template double
  step_to_zero_jacobian<3>(const dealii::Tensor<2, 3> &,
                           const dealii::Tensor<2, 3> &);
} // namespace vbe
