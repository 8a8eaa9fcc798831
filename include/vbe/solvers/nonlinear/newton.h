#pragma once

#include <vbe/solvers/linear/linear_solver.h>
#include <vbe/solvers/nonlinear/minimizer.h>

namespace vbe
{
  /**
   * @brief Newton's method on E with a backtracking Armijo line search.
   *
   * Direction from H dx = -g; if it is not a descent direction (indefinite
   * H) or the linear solve fails, the gradient direction (scaled to the
   * size of the Newton step) is used and counted. Infeasible trial points
   * (E = +infinity) are rejected like any other that fails Armijo.
   */
  template <int dim>
  class NewtonMinimizer : public Minimizer<dim>
  {
  public:
    NewtonMinimizer(const NonlinearSolverParameters &parameters,
                    const LinearSolverParameters    &linear_parameters,
                    const ConvergenceTest           &convergence,
                    dealii::TimerOutput             *timer = nullptr);

    MinimizerReport
    minimize(const IncrementalPotential<dim> &potential,
             VectorType                      &u,
             double                           time_step) override;

  private:
    NonlinearSolverParameters parameters;
    ConvergenceTest           convergence;
    LinearSolver              linear_solver;
    dealii::TimerOutput      *timer;
    MatrixType                hessian;
    bool                      hessian_ready = false;
  };
} // namespace vbe
