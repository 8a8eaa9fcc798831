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
} // namespace vbe
