#pragma once

#include <vbe/fem/linear_coarse_level.h>
#include <vbe/solvers/linear/linear_solver_parameters.h>

#include <deal.II/base/subscriptor.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <memory>

class Epetra_MultiVector;

namespace vbe
{
  /**
   * @brief Two-level p-multigrid V-cycle for the Q_p (p >= 2) Newton matrix.
   *
   * ML's aggregation sees the Q_p matrix only as a graph, and its CG
   * iterations grow with the mesh for Q2 (doc/solvers.md). Here the
   * Q_p level is smoothed by a Chebyshev polynomial in D^-1 H, and the
   * rest is corrected on the Galerkin operator P^T H P of FE_Q(1)^dim on
   * the same mesh (LinearCoarseLevel), which ML treats as well as any Q1
   * matrix. One application, with x = 0 at the start:
   *
   *   x <- S b;  x <- x + P A_1^-1 P^T (b - H x);  x <- x + S (b - H x)
   *
   * with A_1^-1 one ML V-cycle. The same S before and after keeps the
   * preconditioner symmetric, so CG can use it.
   */
  class PMultigridPreconditioner : public dealii::Subscriptor
  {
  public:
    /**
     * Forms P^T H P and sets up the smoother and the coarse AMG (with the
     * AMG entries of @p parameters). @p matrix and @p coarse must outlive
     * this object's use.
     */
    void
    initialize(const MatrixType             &matrix,
               const LinearCoarseLevel      &coarse,
               const LinearSolverParameters &parameters);

    void
    vmult(VectorType &x, const VectorType &b) const;

    /** Jacobi: the inverse diagonal of H. (deal.II's DiagonalMatrix
     * would instantiate a serial-only setup path for Trilinos vectors.) */
    struct InverseDiagonal
    {
      VectorType values;
      void
      vmult(VectorType &dst, const VectorType &src) const
      {
        dst = src;
        dst.scale(values);
      }
    };

  private:
    using Smoother =
      dealii::PreconditionChebyshev<MatrixType, VectorType, InverseDiagonal>;

    const MatrixType                         *matrix = nullptr;
    const LinearCoarseLevel                  *coarse = nullptr;
    MatrixType                                coarse_matrix;
    Smoother                                  smoother;
    dealii::TrilinosWrappers::PreconditionAMG coarse_amg;
    std::unique_ptr<Epetra_MultiVector>       coarse_null_space;
    mutable VectorType residual, correction, coarse_residual, coarse_correction;
    mutable VectorType coarse_scratch[2]; // of the coarse cycles after the first
    unsigned int       coarse_cycles = 1;
  };
} // namespace vbe
