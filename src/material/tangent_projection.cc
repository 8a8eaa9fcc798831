#include <vbe/material/tangent_projection.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vbe
{
  namespace
  {
    constexpr int
    matrix_size(const int dim)
    {
      return dim * dim;
    }

    template <int dim>
    Eigen::Matrix<double, matrix_size(dim), matrix_size(dim)>
    to_matrix(const dealii::Tensor<4, dim> &A)
    {
      Eigen::Matrix<double, matrix_size(dim), matrix_size(dim)> M;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int J = 0; J < dim; ++J)
          for (unsigned int k = 0; k < dim; ++k)
            for (unsigned int L = 0; L < dim; ++L)
              M(i * dim + J, k * dim + L) = A[i][J][k][L];
      return M;
    }

    template <int dim>
    dealii::Tensor<4, dim>
    to_tensor(const Eigen::Matrix<double, matrix_size(dim), matrix_size(dim)> &M)
    {
      dealii::Tensor<4, dim> A;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int J = 0; J < dim; ++J)
          for (unsigned int k = 0; k < dim; ++k)
            for (unsigned int L = 0; L < dim; ++L)
              A[i][J][k][L] = M(i * dim + J, k * dim + L);
      return A;
    }

    // V max(Lambda, 0) V^T of a symmetric matrix.
    template <typename Matrix>
    Matrix
    clamp_eigenvalues(const Matrix &symmetric)
    {
      const Eigen::SelfAdjointEigenSolver<Matrix> solver(symmetric);
      if (solver.info() != Eigen::Success)
        throw std::runtime_error("PSD projection: eigen-decomposition failed");
      const auto &values  = solver.eigenvalues();
      const auto &vectors = solver.eigenvectors();
      Matrix      result  = Matrix::Zero(symmetric.rows(), symmetric.cols());
      for (Eigen::Index m = 0; m < values.size(); ++m)
        if (values(m) > 0.0)
          result.noalias() += values(m) * vectors.col(m) * vectors.col(m).transpose();
      return result;
    }
  } // namespace

  template <int dim>
  dealii::Tensor<4, dim>
  project_tangent_to_psd(const dealii::Tensor<4, dim> &A)
  {
    using Matrix   = Eigen::Matrix<double, matrix_size(dim), matrix_size(dim)>;
    const Matrix M = to_matrix(A);
    const Matrix S = 0.5 * (M + M.transpose());
    return to_tensor<dim>(clamp_eigenvalues(S));
  }

  void
  project_matrix_to_psd(dealii::FullMatrix<double> &cell_matrix)
  {
    const unsigned int n = cell_matrix.m();
    if (cell_matrix.n() != n)
      throw std::invalid_argument("project_matrix_to_psd: matrix not square");
    Eigen::MatrixXd S(n, n);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        S(i, j) = 0.5 * (cell_matrix(i, j) + cell_matrix(j, i));
    const Eigen::MatrixXd P = clamp_eigenvalues(S);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        cell_matrix(i, j) = P(i, j);
  }

  template <int dim>
  bool
  is_positive_semidefinite(const dealii::Tensor<4, dim> &A, const double tolerance)
  {
    using Matrix   = Eigen::Matrix<double, matrix_size(dim), matrix_size(dim)>;
    const Matrix M = to_matrix(A);
    const Matrix S = 0.5 * (M + M.transpose());
    const Eigen::SelfAdjointEigenSolver<Matrix> solver(S, Eigen::EigenvaluesOnly);
    const auto  &values  = solver.eigenvalues();
    const double max_abs = values.cwiseAbs().maxCoeff();
    const double asymmetry = (M - M.transpose()).cwiseAbs().maxCoeff();
    return asymmetry <= tolerance * max_abs &&
           values.minCoeff() >= -tolerance * max_abs;
  }

  template dealii::Tensor<4, 2>
  project_tangent_to_psd<2>(const dealii::Tensor<4, 2> &);
  template dealii::Tensor<4, 3>
  project_tangent_to_psd<3>(const dealii::Tensor<4, 3> &);
  template bool
  is_positive_semidefinite<2>(const dealii::Tensor<4, 2> &, double);
  template bool
  is_positive_semidefinite<3>(const dealii::Tensor<4, 3> &, double);
} // namespace vbe
