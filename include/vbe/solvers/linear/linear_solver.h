#pragma once

#include <vbe/fem/discretization.h>
#include <vbe/scene/scene.h>

#include <memory>
#include <string>

class Amesos_BaseSolver;
class Epetra_LinearProblem;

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
   * Direct solvers (Amesos KLU, MUMPS) keep the symbolic factorization for
   * as long as the matrix object (and so its sparsity) stays the same, and
   * refactor numerically at every setup().
   */
  class LinearSolver
  {
  public:
    explicit LinearSolver(const LinearSolverParameters &parameters);
    ~LinearSolver();

    /** Prepares to solve with @p matrix (factorizes it). */
    LinearSolveReport
    setup(const MatrixType &matrix);

    /** Solves matrix * x = b with the matrix of the last setup(). */
    LinearSolveReport
    solve(VectorType &x, const VectorType &b);

  private:
    LinearSolverParameters                parameters;
    const MatrixType                     *matrix = nullptr;
    std::unique_ptr<Epetra_LinearProblem> problem;
    std::unique_ptr<Amesos_BaseSolver>    direct;
  };
} // namespace vbe
