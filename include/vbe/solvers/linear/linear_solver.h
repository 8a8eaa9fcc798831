#pragma once

#include <vbe/fem/discretization.h>
#include <vbe/solvers/linear/linear_solver_parameters.h>

#include <deal.II/lac/trilinos_precondition.h>

#include <memory>
#include <string>
#include <vector>

class Amesos_BaseSolver;
class Epetra_LinearProblem;
class Epetra_MultiVector;

namespace vbe
{
  /** What one linear solve did. */
  struct LinearSolveReport
  {
    bool         success    = false;
    unsigned int iterations = 0; // 1 for a direct solve
    std::string  message;
  };

  /**
   * @brief The Trilinos solver of the Newton systems H dx = -g.
   *
   * Direct (Amesos KLU, MUMPS): the symbolic factorization is kept for as
   * long as the matrix object (and so its sparsity) stays the same, and the
   * matrix is refactored numerically at every setup(). Iterative (AztecOO
   * CG, GMRES) with ML AMG (near-null space: rigid-body modes), ILU, IC,
   * SSOR or Jacobi; the AMG hierarchy is rebuilt every 'AMG rebuild
   * interval' setups and reused (lagged) in between.
   */
  class LinearSolver
  {
  public:
    /**
     * @p rigid_body_modes: dim (dim+1)/2 owned vectors spanning the kernel
     * of the unconstrained elastic operator, for AMG; may be empty.
     */
    LinearSolver(const LinearSolverParameters  &parameters,
                 std::vector<VectorType>        rigid_body_modes = {});
    ~LinearSolver();

    /** Prepares to solve with @p matrix (factorizes it / sets up AMG). */
    LinearSolveReport
    setup(const MatrixType &matrix);

    /**
     * Solves matrix * x = b with the matrix of the last setup(), to the
     * relative residual @p relative_tolerance for iterative solvers (0: the
     * parameter file's). Direct solvers ignore it.
     */
    LinearSolveReport
    solve(VectorType &x, const VectorType &b, double relative_tolerance = 0);

    bool
    is_direct() const;

  private:
    LinearSolverParameters                parameters;
    std::vector<VectorType>               rigid_body_modes;
    const MatrixType                     *matrix = nullptr;
    unsigned int                          n_setups = 0;
    std::unique_ptr<Epetra_LinearProblem> problem;
    std::unique_ptr<Amesos_BaseSolver>    direct;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionBase> preconditioner;
    std::unique_ptr<Epetra_MultiVector>   null_space;
  };
} // namespace vbe
