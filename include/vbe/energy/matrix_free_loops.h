#pragma once

#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>
#include <deal.II/matrix_free/tools.h>

#include <algorithm>
#include <functional>
#include <type_traits>
#include <utility>

namespace vbe
{
  /** The vectors of the matrix-free operators (MatrixFree needs deal.II's
   * own distributed vectors; Trilinos vectors do not work with it in
   * parallel). */
  using LevelVector = dealii::LinearAlgebra::distributed::Vector<double>;

  /**
   * Copies the owned entries of @p from into @p to: a Trilinos vector and
   * a MatrixFree vector of the same DoFHandler hold their owned dofs in
   * the same order, so the matrix-free operators and solvers move data
   * between the two with this.
   */
  template <typename To, typename From>
  void
  copy_owned(To &to, const From &from)
  {
    AssertThrow(to.locally_owned_size() == from.locally_owned_size(),
                dealii::ExcMessage("vectors of different partitions"));
    std::copy(from.begin(), from.end(), to.begin());
  }

  /**
   * Calls kernel(integral_constant<degree>, integral_constant<n_q>) with
   * compile-time sizes where they are instantiated, (-1, 0): the
   * runtime-degree FEEvaluation otherwise. What the matrix-free operators
   * (MatrixFreeHessian, MassOperator) dispatch their cell kernels with.
   */
  template <typename Kernel>
  void
  dispatch_degree(const unsigned int degree,
                  const unsigned int n_q,
                  const Kernel      &kernel)
  {
    using std::integral_constant;
    if (n_q == 2 && degree == 1)
      kernel(integral_constant<int, 1>(), integral_constant<int, 2>());
    else if (n_q == 3 && degree == 1)
      kernel(integral_constant<int, 1>(), integral_constant<int, 3>());
    else if (n_q == 3 && degree == 2)
      kernel(integral_constant<int, 2>(), integral_constant<int, 3>());
    else if (n_q == 4 && degree == 1)
      kernel(integral_constant<int, 1>(), integral_constant<int, 4>());
    else if (n_q == 4 && degree == 3)
      kernel(integral_constant<int, 3>(), integral_constant<int, 4>());
    else if (n_q == 5 && degree == 1)
      kernel(integral_constant<int, 1>(), integral_constant<int, 5>());
    else if (n_q == 5 && degree == 2)
      kernel(integral_constant<int, 2>(), integral_constant<int, 5>());
    else if (n_q == 5 && degree == 4)
      kernel(integral_constant<int, 4>(), integral_constant<int, 5>());
    else
      kernel(integral_constant<int, -1>(), integral_constant<int, 0>());
  }

  /** The FEEvaluation of FE_Q(degree)^dim with n_q points per direction
   * (-1, 0: sizes at run time), as dispatch_degree hands them over. */
  template <int dim, typename Degree, typename PointsPerDirection>
  using VectorEvaluator =
    dealii::FEEvaluation<dim, Degree::value, PointsPerDirection::value, dim,
                         double>;

  /**
   * dst = sum over the cell batches of @p integrate(phi) on src: phi holds
   * a batch's dof values of src (constraints applied), @p integrate
   * evaluates, submits and integrates them, and the result is added into
   * dst; on @p level of @p data, of element @p degree with @p n_q points per
   * direction. Constrained rows of dst are zero, or, with @p add, dst keeps
   * what it held and the sum is added to it.
   */
  template <int dim, typename Vector, typename CellOperation>
  void
  matrix_free_product(const dealii::MatrixFree<dim, double> &data,
                      const unsigned int                     level,
                      const unsigned int                     degree,
                      const unsigned int                     n_q,
                      Vector                                &dst,
                      const Vector                          &src,
                      const CellOperation                   &integrate,
                      const bool                             add = false)
  {
    dispatch_degree(degree, n_q, [&](const auto p, const auto q) {
      using Evaluator = VectorEvaluator<dim, decltype(p), decltype(q)>;
      const auto cells = [&](const dealii::MatrixFree<dim, double> &mf,
                             Vector                                &out,
                             const Vector                          &in,
                             const std::pair<unsigned int, unsigned int> &range) {
        Evaluator phi(mf, level);
        for (unsigned int batch = range.first; batch < range.second; ++batch)
          {
            phi.reinit(batch);
            phi.read_dof_values(in);
            integrate(phi);
            phi.distribute_local_to_global(out);
          }
      };
      data.template cell_loop<Vector, Vector>(cells, dst, src, !add);
    });
  }

  /** The diagonal of the operator matrix_free_product applies with
   * @p integrate, into @p diagonal (MatrixFreeTools, column by column of
   * each cell). */
  template <int dim, typename Vector, typename CellOperation>
  void
  matrix_free_diagonal(const dealii::MatrixFree<dim, double> &data,
                       const unsigned int                     level,
                       const unsigned int                     degree,
                       const unsigned int                     n_q,
                       Vector                                &diagonal,
                       const CellOperation                   &integrate)
  {
    dispatch_degree(degree, n_q, [&](const auto p, const auto q) {
      using Evaluator = VectorEvaluator<dim, decltype(p), decltype(q)>;
      const std::function<void(Evaluator &)> local = [&](Evaluator &phi) {
        integrate(phi);
      };
      dealii::MatrixFreeTools::compute_diagonal(data, diagonal, local, level);
    });
  }
} // namespace vbe
