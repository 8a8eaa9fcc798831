#pragma once

#include <vbe/solvers/linear/linear_solver.h>
#include <vbe/solvers/nonlinear/minimizer.h>

namespace vbe
{
  /**
   * @brief Newton's method on E with a filtered backtracking Armijo line
   * search: the reference backend.
   *
   * Direction: H dx = -g with the scene's Hessian projection. When the
   * solve fails or dx is not a descent direction, the fallback chain is
   * the projected Hessian (if the scene did not project), then H + w M (M
   * the mass matrix, w growing tenfold), then -g; each use is counted.
   * The line search first caps the step so that J stays positive at every
   * quadrature point for models undefined at J <= 0, then backtracks on E;
   * non-finite energies are rejected.
   */
  template <int dim>
  class NewtonMinimizer : public Minimizer<dim>
  {
  public:
    /**
     * @p mass_matrix: the (condensed) mass matrix for the H + w M fallback,
     * with the same sparsity as the Hessian; may be null (no such fallback).
     */
    NewtonMinimizer(const NonlinearSolverParameters &parameters,
                    const LinearSolverParameters    &linear_parameters,
                    const ConvergenceTest           &convergence,
                    MultigridData                    multigrid,
                    const MatrixType                *mass_matrix,
                    dealii::TimerOutput             *timer = nullptr);

    MinimizerReport
    minimize(const IncrementalPotential<dim> &potential,
             VectorType                      &u,
             double                           time_step) override;

    /** Forgets the lagged preconditioner and the Hessian's pattern as
     * contact widened it (a resumed run starts from the cells' pattern,
     * and the pattern decides a direct solver's ordering). */
    void
    forget_reused_state() override
    {
      linear_solver.forget_preconditioner();
      matrices_ready = false;
    }

  private:
    /**
     * One call of minimize(), in the phases of a Newton iteration: the
     * convergence decision, the direction down the fallback chain, the
     * feasible step, the line search, the record of the iteration.
     */
    class Solve;

    /** Solves @p matrix dx = -g; true if dx is a finite descent direction. */
    bool
    try_direction(const MatrixType &matrix,
                  const VectorType &gradient,
                  double            tolerance,
                  VectorType       &direction,
                  IterationRecord  &record);

    NonlinearSolverParameters parameters;
    LinearSolverParameters    linear_parameters;
    ConvergenceTest           convergence;
    // The matrices come before the solver that keeps pointers to them:
    // members die in reverse order, and Amesos_Mumps' destructor reads its
    // matrix (a use after free that crashed large MUMPS runs at exit).
    MatrixType                hessian, regularized;
    LinearSolver              linear_solver;
    const MatrixType         *mass_matrix;
    dealii::TimerOutput      *timer;
    HessianProjection         projection;
    bool                      matrices_ready = false;
  };
} // namespace vbe
