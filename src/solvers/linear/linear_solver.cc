#include <vbe/solvers/linear/linear_solver.h>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Epetra_LinearProblem.h>

#include <stdexcept>

namespace vbe
{
  namespace
  {
    std::string
    amesos_name(const std::string &solver)
    {
      if (solver == "klu")
        return "Amesos_Klu";
      if (solver == "mumps")
        return "Amesos_Mumps";
      throw std::invalid_argument("unknown direct solver " + solver);
    }
  } // namespace

  LinearSolver::LinearSolver(const LinearSolverParameters &parameters_)
    : parameters(parameters_)
  {}

  LinearSolver::~LinearSolver() = default;

  LinearSolveReport
  LinearSolver::setup(const MatrixType &new_matrix)
  {
    LinearSolveReport report;
    if (matrix != &new_matrix || !direct)
      {
        // A new matrix object may have a new sparsity: start over.
        matrix = &new_matrix;
        problem = std::make_unique<Epetra_LinearProblem>();
        problem->SetOperator(
          const_cast<Epetra_CrsMatrix *>(&new_matrix.trilinos_matrix()));
        Amesos factory;
        direct.reset(factory.Create(amesos_name(parameters.solver), *problem));
        if (!direct)
          {
            report.message = "Amesos solver " + parameters.solver +
                             " is not available in this Trilinos build";
            return report;
          }
        if (const int ierr = direct->SymbolicFactorization(); ierr != 0)
          {
            direct.reset();
            report.message =
              "symbolic factorization failed (Amesos error " +
              std::to_string(ierr) + ")";
            return report;
          }
      }
    if (const int ierr = direct->NumericFactorization(); ierr != 0)
      {
        report.message = "numeric factorization failed (Amesos error " +
                         std::to_string(ierr) + "): singular matrix?";
        return report;
      }
    report.success = true;
    return report;
  }

  LinearSolveReport
  LinearSolver::solve(VectorType &x, const VectorType &b)
  {
    LinearSolveReport report;
    problem->SetLHS(&x.trilinos_vector());
    problem->SetRHS(const_cast<Epetra_MultiVector *>(
      static_cast<const Epetra_MultiVector *>(&b.trilinos_vector())));
    if (const int ierr = direct->Solve(); ierr != 0)
      {
        report.message =
          "direct solve failed (Amesos error " + std::to_string(ierr) + ")";
        return report;
      }
    report.success    = true;
    report.iterations = 1;
    return report;
  }
} // namespace vbe
