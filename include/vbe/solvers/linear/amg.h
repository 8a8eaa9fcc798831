#pragma once

#include <vbe/fem/discretization.h>
#include <vbe/solvers/linear/linear_solver_parameters.h>

#include <deal.II/lac/trilinos_precondition.h>

#include <memory>
#include <vector>

class Epetra_MultiVector;

namespace vbe
{
  /**
   * Sets up ML smoothed aggregation on @p matrix with the AMG entries of
   * @p parameters and @p rigid_body_modes (owned vectors of the matrix's row
   * map; may be empty) as near-null space. @p null_space holds the modes in
   * ML's layout and must live as long as @p amg.
   */
  void
  initialize_amg(dealii::TrilinosWrappers::PreconditionAMG &amg,
                 const MatrixType                          &matrix,
                 const std::vector<VectorType>             &rigid_body_modes,
                 const LinearSolverParameters              &parameters,
                 std::unique_ptr<Epetra_MultiVector>       &null_space);

  /**
   * @p cycles V-cycles B of @p amg on matrix x = b from x = 0, each on the
   * last one's residual: x <- x + B (b - matrix x). ML's cycle is
   * symmetric, so any count is a symmetric preconditioner for CG, nearer
   * matrix^-1 with each cycle. @p residual and @p correction are scratch
   * vectors of b's partition.
   */
  void
  apply_amg_cycles(const dealii::TrilinosWrappers::PreconditionAMG &amg,
                   const MatrixType                                &matrix,
                   unsigned int                                     cycles,
                   VectorType                                      &x,
                   const VectorType                                &b,
                   VectorType                                      &residual,
                   VectorType                                      &correction);
} // namespace vbe
