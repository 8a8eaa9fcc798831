#pragma once

#include <vbe/energy/matrix_free_hessian.h>
#include <vbe/solvers/linear/linear_solver.h>
#include <vbe/solvers/linear/linear_solver_parameters.h>
#include <vbe/solvers/linear/preconditioner_reuse.h>

#include <deal.II/lac/trilinos_precondition.h>

#include <memory>
#include <vector>

class Epetra_MultiVector;

namespace vbe
{
  /** Whether Newton goes matrix-free, and why it cannot where it cannot. */
  struct MatrixFreeChoice
  {
    bool        use = false;
    std::string refusal; // empty where it can
  };

  /**
   * The dof count from which 'Matrix free = auto' goes matrix-free at
   * degree >= 2: where bench/performance/matrix_free.py measured it faster
   * per step than the assembled Hessian with its p-multigrid
   * (doc/matrix_free.md).
   */
  dealii::types::global_dof_index
  auto_matrix_free_dof_limit(const LinearProblemSize &size);

  /**
   * The one place that decides 'Matrix free' (so that no minimizer
   * branches on names): @p parameters as the scene gave them, @p resolved
   * with 'Solver = auto' decided, @p backend the nonlinear backend,
   * @p counts_inertia whether every Newton matrix's pivots are counted.
   */
  template <int dim>
  MatrixFreeChoice
  choose_matrix_free(const LinearSolverParameters    &parameters,
                     const LinearSolverParameters    &resolved,
                     const LinearProblemSize         &size,
                     const IncrementalPotential<dim> &potential,
                     HessianProjection                projection,
                     const std::string               &backend,
                     bool                             counts_inertia);

  /**
   * @brief CG on the matrix-free Hessian (MatrixFreeHessian), preconditioned
   * by a multigrid V-cycle on matrix-free levels: Chebyshev smoothing in
   * D^-1 H on every level above the coarsest (D the diagonal, computed
   * without a matrix), polynomial and geometric transfer
   * (MGTransferGlobalCoarsening), and ML V-cycles (rigid-body modes as
   * near-null space) on the coarsest level, a Q1 level whose matrix is
   * the only one assembled, from its cached quadrature-point tangent.
   *
   * The levels: where the mesh is a uniform refinement of its coarse mesh
   * ('Matrix free mesh levels'), Q_p on each coarser mesh, then Q_p, ...,
   * Q1 on the coarse mesh; each coarser mesh caches its own tangent at the
   * iterate interpolated to it. Otherwise Q_p, Q_p/2, ..., Q1 on the mesh
   * itself, sharing the fine level's cached tangent.
   *
   * The Newton minimizer calls linearize() where it would assemble H,
   * setup() where it would factorize or build a preconditioner, and
   * solve() with the forcing tolerance; vectors are the minimizer's
   * Trilinos vectors, copied to the levels' distributed vectors at the
   * ends of a solve.
   */
  template <int dim>
  class MatrixFreeMultigrid
  {
  public:
    MatrixFreeMultigrid(const IncrementalPotential<dim> &potential,
                        const LinearSolverParameters    &parameters);
    ~MatrixFreeMultigrid();

    /** H at @p u (projected per quadrature point if asked), no shift. */
    void
    linearize(const VectorType &u, HessianProjection projection);

    /** Frees the levels' cached tangents and CG's pooled vectors until
     * the next linearize() (the minimizer calls it when a minimization
     * ends, so that output between steps does not sit on them); the
     * smoothers and the coarse AMG stay for reuse. */
    void
    release_tangent();

    /** Smoothers and coarse solve for H + @p mass_shift M: built anew for
     * a new shift, else kept across linearizations while they serve
     * ('AMG reuse', 'AMG rebuild factor', as for the assembled AMG). */
    LinearSolveReport
    setup(double mass_shift);

    /** x = (H + shift M)^-1 b to the relative residual @p tolerance. */
    LinearSolveReport
    solve(VectorType &x, const VectorType &b, double tolerance);

    /** The largest diagonal entry of H (unshifted) on the finest level:
     * the stiffness scale of the regularized fallback. */
    double
    max_diagonal() const
    {
      return largest_diagonal;
    }

    /** The coarser meshes whose geometric levels the multigrid has
     * ('Matrix free mesh levels'; 0 without a hierarchy). */
    unsigned int
    n_mesh_levels() const
    {
      return mesh_levels.size();
    }

    class Levels;

  private:
    /** Diagonals, Chebyshev bounds, the Q1 matrix and its AMG, now. */
    LinearSolveReport
    build(double mass_shift);

    LinearSolverParameters                  parameters;
    std::unique_ptr<MatrixFreeHessian<dim>> operator_levels;
    // Q1 on the coarser meshes of the hierarchy, coarsest first.
    std::vector<std::unique_ptr<MatrixFreeHessian<dim>>> mesh_levels;
    std::unique_ptr<Levels>                 levels;
    bool                                    ready = false;
    bool                                    linearized = false; // since setup
    PreconditionerReuse                     reuse;
    double                                  prepared_shift = 0.0;
    double                                  largest_diagonal = 0.0;
  };
} // namespace vbe
