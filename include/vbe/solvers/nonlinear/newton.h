#pragma once

#include <vbe/energy/mass_operator.h>
#include <vbe/solvers/linear/linear_solver.h>
#include <vbe/solvers/nonlinear/minimizer.h>

#include <memory>

namespace vbe
{
  template <int dim>
  class MatrixFreeMultigrid;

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
     * @p mass: the (condensed) mass matrix for the H + w M fallback;
     * may be null (no such fallback).
     */
    NewtonMinimizer(const NonlinearSolverParameters &parameters,
                    const LinearSolverParameters    &linear_parameters,
                    const ConvergenceTest           &convergence,
                    MultigridData                    multigrid,
                    const MassOperator<dim>         *mass,
                    dealii::TimerOutput             *timer = nullptr);
    ~NewtonMinimizer() override;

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
      inertia_solver.reset();
      matrices_ready = false;
    }

    /** While set, an iteration whose Newton matrix gives no descent
     * tries H + w M with w = @p shift first (growing tenfold), before the
     * projected Hessian: off a saddle, the shift of the measured smallest
     * eigenvalue keeps the step along the negative curvature long, where
     * the projected Hessian creeps. */
    void
    set_curvature_shift(const double shift) override
    {
      curvature_shift = shift;
    }

    /** Solves the Newton systems with @p solver (CG on the matrix-free
     * tangent with its p-multigrid) instead of assembling H; the fallback
     * chain is the same (projected per quadrature point, H + w M). */
    void
    use_matrix_free(std::unique_ptr<MatrixFreeMultigrid<dim>> solver);

    /** Counts the negative eigenvalues of every Newton matrix (MUMPS'
     * inertia; an extra factorization unless the solver is MUMPS) into
     * IterationRecord::negative_pivots: a diagnosis of where the iteration
     * met indefinite Hessians. */
    void
    count_inertia_each_iteration(const bool count)
    {
      count_inertia = count;
    }

  private:
    /**
     * One call of minimize(), in the phases of a Newton iteration: the
     * convergence decision, the direction down the fallback chain, the
     * feasible step, the line search, the record of the iteration.
     */
    class Solve;

    /** Solves @p matrix dx = -g; true if dx is a finite descent direction.
     * @p newton_matrix: the iteration's first matrix, whose inertia goes
     * into the record. */
    bool
    try_direction(const MatrixType &matrix,
                  const VectorType &gradient,
                  double            tolerance,
                  VectorType       &direction,
                  IterationRecord  &record,
                  bool              newton_matrix = false);

    /** try_direction() with the matrix-free H + @p mass_shift M. */
    bool
    try_matrix_free_direction(double            mass_shift,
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
    const MassOperator<dim>  *mass;
    dealii::TimerOutput      *timer;
    HessianProjection         projection;
    bool                      matrices_ready = false;
    bool                      count_inertia  = false;
    double                    curvature_shift = 0.0;
    std::unique_ptr<LinearSolver> inertia_solver; // when not MUMPS itself
    std::unique_ptr<MatrixFreeMultigrid<dim>> matrix_free; // or assembled H
  };
} // namespace vbe
