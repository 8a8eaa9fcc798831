#pragma once

#include <vbe/fem/discretization.h>
#include <vbe/fem/linear_coarse_level.h>
#include <vbe/solvers/linear/linear_solver_parameters.h>
#include <vbe/solvers/linear/matrix_identity.h>
#include <vbe/solvers/linear/mumps_solver.h>
#include <vbe/solvers/linear/p_multigrid.h>
#include <vbe/solvers/linear/preconditioner_reuse.h>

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
    int          negative_pivots = -1; // MUMPS' inertia of H; -1: unknown
  };

  /** What the AMG and p-multigrid preconditioners know of the mesh. */
  struct MultigridData
  {
    /** dim (dim+1)/2 owned vectors per body spanning the kernel of the
     * unconstrained elastic operator; may be empty. */
    std::vector<VectorType>                  rigid_body_modes;
    /** The Q1 level of a degree >= 2 discretization, for 'pmg'. */
    std::shared_ptr<const LinearCoarseLevel> coarse_level;
  };

  /** What 'Solver = auto' decides from. */
  struct LinearProblemSize
  {
    unsigned int                    dimension = 3;
    unsigned int                    degree    = 1;
    dealii::types::global_dof_index n_dofs    = 0;
    unsigned int                    n_ranks   = 1;
  };

  /**
   * The dof count below which 'auto' picks the direct solver: the
   * crossover of MUMPS and CG+AMG seconds per Newton iteration measured by
   * bench/performance (doc/performance.md) for this dimension and degree.
   */
  dealii::types::global_dof_index
  auto_direct_dof_limit(const LinearProblemSize &size);

  /**
   * @p parameters with 'auto' replaced by the concrete choice for @p size
   * (anything else is returned as it is): the one place that decides it,
   * so that no minimizer branches on solver names.
   */
  LinearSolverParameters
  resolve_linear_solver(const LinearSolverParameters &parameters,
                        const LinearProblemSize      &size);

  /**
   * @brief The Trilinos solver of the Newton systems H dx = -g.
   *
   * Direct (Amesos KLU; MUMPS called directly in symmetric mode, see
   * MumpsSolver): the symbolic factorization is kept for as long as the
   * matrix object and its sparsity stay the same (MatrixIdentity), and
   * the matrix is refactored numerically at every setup(). Iterative (AztecOO
   * CG, GMRES) with ML AMG (near-null space: rigid-body modes), ILU, IC,
   * SSOR or Jacobi. The AMG hierarchy is reused (lagged) across setups
   * with the same matrix object: adaptively (rebuilt when the CG iterations
   * per decade of residual reduction grow past 'AMG rebuild factor' times
   * those of the first solve after the last rebuild, or when a lagged solve
   * fails) or every 'AMG rebuild interval' setups.
   */
  class LinearSolver
  {
  public:
    /**
     * @p multigrid: near-null space (and coarse level) for AMG and 'pmg'.
     * @p kind: what the caller knows of its matrices (positive definite
     * when the Hessian is projected), for MUMPS' symmetric factorization.
     */
    LinearSolver(const LinearSolverParameters &parameters,
                 MultigridData                 multigrid = {},
                 SymmetricMatrixKind kind = SymmetricMatrixKind::indefinite);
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

    /**
     * One application of the inverse the last setup() prepared: the solve
     * of a direct solver, one cycle of the iterative solvers'
     * preconditioner (for an outer Krylov method such as ROL's CG).
     */
    LinearSolveReport
    apply_preconditioner(VectorType &x, const VectorType &b);

    /**
     * What an outer Krylov method that applied the preconditioner (ROL's
     * CG) did with it: @p iterations to the relative residual
     * @p tolerance. Feeds the adaptive AMG reuse as an inner solve does.
     */
    void
    report_outer_iterations(const unsigned int iterations,
                            const double       tolerance)
    {
      reuse.judge(iterations, tolerance);
    }

    bool
    is_direct() const;

    /** Drops the preconditioner kept for reuse (and the reuse counters):
     * the next setup builds a fresh one, as a new solver would. */
    void
    forget_preconditioner();

  private:
    /** Builds the preconditioner of the iterative solvers for @p matrix. */
    LinearSolveReport
    build_preconditioner(const MatrixType &matrix);

    /** The AztecOO solve with the current preconditioner. */
    LinearSolveReport
    iterative_solve(VectorType &x, const VectorType &b, double tolerance);

    LinearSolverParameters                parameters;
    MultigridData                         multigrid;
    const MatrixType                     *matrix = nullptr;
    MatrixIdentity                        prepared_for; // what setup() saw
    PreconditionerReuse                   reuse; // when AMG/pmg is rebuilt
    std::unique_ptr<Epetra_LinearProblem> problem;
    std::unique_ptr<Amesos_BaseSolver>    direct;
    SymmetricMatrixKind                   matrix_kind;
    std::unique_ptr<MumpsSolver>          mumps;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionBase> preconditioner;
    std::unique_ptr<Epetra_MultiVector>   null_space;
    std::unique_ptr<PMultigridPreconditioner> p_multigrid;
  };
} // namespace vbe
