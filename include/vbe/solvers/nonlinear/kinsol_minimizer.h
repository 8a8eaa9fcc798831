#pragma once

#include <vbe/solvers/linear/linear_solver.h>
#include <vbe/solvers/nonlinear/minimizer.h>

namespace vbe
{
  /**
   * @brief SUNDIALS KINSOL on grad E(u) = 0, through deal.II's
   * SUNDIALS::KINSOL wrapper, with the same Trilinos vectors, matrices and
   * linear-solver menu as Newton.
   *
   * Strategies: 'newton' (full steps), 'linesearch' (KINSOL's line search
   * on 1/2 |D_F F|^2, which cannot see E), 'picard' (the Hessian set up by
   * KINSOL at the start is kept: a chord method), 'fixed_point'
   * (u <- u - H(u_0)^{-1} grad E(u), optionally Anderson-accelerated).
   *
   * KINSOL's own stopping test is set from the scene's convergence test so
   * that passing it implies passing ours; the result is then judged by the
   * common measure (|g| in the fixed norm), whatever KINSOL reported.
   * Callbacks never throw into C: failures become KINSOL error codes
   * (recoverable for infeasible states), counted and reported in words.
   */
  template <int dim>
  class KinsolMinimizer : public Minimizer<dim>
  {
  public:
    KinsolMinimizer(const NonlinearSolverParameters &parameters,
                    const LinearSolverParameters    &linear_parameters,
                    const ConvergenceTest           &convergence,
                    MultigridData                    multigrid,
                    dealii::TimerOutput             *timer = nullptr);

    MinimizerReport
    minimize(const IncrementalPotential<dim> &potential,
             VectorType                      &u,
             double                           time_step) override;

    /** Forgets the lagged preconditioner and the widened Hessian
     * pattern (see NewtonMinimizer::forget_reused_state). */
    void
    forget_reused_state() override
    {
      linear_solver.forget_preconditioner();
      hessian_ready = false;
    }

  private:
    NonlinearSolverParameters parameters;
    ConvergenceTest           convergence;
    MatrixType                hessian; // outlives linear_solver (see newton.h)
    LinearSolver              linear_solver;
    dealii::TimerOutput      *timer;
    bool                      hessian_ready = false;
  };
} // namespace vbe
