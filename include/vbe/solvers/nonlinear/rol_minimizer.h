#pragma once

#include <vbe/solvers/linear/linear_solver.h>
#include <vbe/solvers/nonlinear/minimizer.h>

namespace vbe
{
  /**
   * @brief Trilinos ROL's unconstrained optimizers on E itself: its trust
   * region (truncated CG, dogleg, Cauchy point) or its line search
   * (Newton-Krylov, Newton, L-BFGS, steepest descent), on the same value,
   * gradient and Hessian as Newton and the same Linear solver section.
   *
   * ROL sees f = (E - E(u_0)) / S with S the round-off scale of E at the
   * start (PotentialValue::magnitude): a constant shift and scale change no
   * step, and they put ROL's acceptance safeguard (100 eps max(1, |f|))
   * at E's own round-off, so the last steps are not refused for noise.
   * ROL's vectors are full displacement vectors whose constrained entries
   * never change (its steps are zero there; hanging-node values are
   * recomputed from their masters before each evaluation). A trial point
   * infeasible anywhere on the straight segment from the last accepted
   * iterate (J <= 0 for models undefined there, a node reaching an
   * obstacle) has f = +inf, which ROL's line search backtracks from and
   * its trust region shrinks from. The result is judged by the common
   * convergence measure, through a ROL status test. Where the inverse
   * ROL asks for turns out not to be positive (v^T M^-1 v <= 0: an
   * indefinite exact Hessian), the projected Hessian replaces it for the
   * rest of the step (counted as a projected fallback).
   */
  template <int dim>
  class RolMinimizer : public Minimizer<dim>
  {
  public:
    RolMinimizer(const NonlinearSolverParameters &parameters,
                 const LinearSolverParameters    &linear_parameters,
                 const ConvergenceTest           &convergence,
                 MultigridData                    multigrid,
                 dealii::TimerOutput             *timer = nullptr);

    MinimizerReport
    minimize(const IncrementalPotential<dim> &potential,
             VectorType                      &u,
             double                           time_step) override;

    /** Forgets the lagged preconditioner and the widened matrix
     * patterns (see NewtonMinimizer::forget_reused_state). */
    void
    forget_reused_state() override
    {
      linear_solver.forget_preconditioner();
      matrices_ready      = false;
      solver_matrix_ready = false;
    }

  private:
    NonlinearSolverParameters parameters;
    ConvergenceTest           convergence;
    // The matrices outlive the solver that points to them (see newton.h).
    MatrixType                hessian, solver_matrix;
    LinearSolver              linear_solver;
    dealii::TimerOutput      *timer;
    bool                      matrices_ready      = false;
    bool                      solver_matrix_ready = false; // allocated
  };
} // namespace vbe
