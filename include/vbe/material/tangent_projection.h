#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/lac/full_matrix.h>

/**
 * @file
 * Numerical projection of tangents and element matrices onto the cone of
 * symmetric positive semidefinite matrices (clamp negative eigenvalues to
 * zero, Teran et al. 2005 style "Hessian projection"). A fourth-order tangent
 * A is viewed as the dim^2 x dim^2 matrix M(i*dim+J, k*dim+L) = A[i][J][k][L].
 */
namespace vbe
{
  /**
   * The closest (Frobenius norm) symmetric PSD tensor to sym(A): symmetrise
   * the dim^2 x dim^2 matrix, eigen-decompose (Eigen::SelfAdjointEigenSolver),
   * replace negative eigenvalues by 0 and map back.
   */
  template <int dim>
  dealii::Tensor<4, dim>
  project_tangent_to_psd(const dealii::Tensor<4, dim> &A);

  /** The same for a square (cell) matrix, in place. */
  void
  project_matrix_to_psd(dealii::FullMatrix<double> &cell_matrix);

  /**
   * Whether A, as a dim^2 x dim^2 matrix, is symmetric and positive
   * semidefinite up to @p tolerance, both relative to the largest
   * |eigenvalue| of sym(A): ||A - A^T||_max <= tolerance * max|eig| and
   * min eig >= -tolerance * max|eig|. The zero tensor is PSD.
   */
  template <int dim>
  bool
  is_positive_semidefinite(const dealii::Tensor<4, dim> &A, double tolerance);
} // namespace vbe
