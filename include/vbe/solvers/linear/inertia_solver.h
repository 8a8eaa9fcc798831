#pragma once

#include <vbe/solvers/linear/linear_solver.h>

#include <memory>

namespace vbe
{
  /**
   * MUMPS' LDL^T with pivoting, on @p parameters' other settings: its
   * setup() reports the inertia of a symmetric matrix (negative_pivots:
   * its negative eigenvalues, by Sylvester's law). What the minimum
   * certificate, Newton's per-iteration inertia log and `vbe buckling`
   * count with.
   */
  inline std::unique_ptr<LinearSolver>
  make_inertia_solver(const LinearSolverParameters &parameters)
  {
    LinearSolverParameters mumps = parameters;
    mumps.solver                 = "mumps";
    return std::make_unique<LinearSolver>(mumps,
                                          MultigridData{},
                                          SymmetricMatrixKind::indefinite);
  }
} // namespace vbe
