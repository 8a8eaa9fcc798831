#include <vbe/solvers/linear/linear_solver.h>

#include <vbe/solvers/linear/amg.h>

#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_solver.h>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Epetra_LinearProblem.h>
#include <Epetra_MultiVector.h>

#include <cmath>
#include <stdexcept>

namespace vbe
{
  namespace TW = dealii::TrilinosWrappers;

  dealii::types::global_dof_index
  auto_direct_dof_limit(const LinearProblemSize &size)
  {
    // CG with a reused AMG hierarchy and Eisenstat-Walker forcing was
    // faster per step than MUMPS at every size measured (from 300 dofs in
    // 3D, 2.7k in 2D, Q1 and Q2; doc/performance.md). Below 1000 dofs
    // both take milliseconds and the factorization also handles an
    // indefinite Hessian without the fallback chain. The size is the
    // place for a dimension- or degree-dependent limit once one is measured.
    (void)size;
    return 1000;
  }

  LinearSolverParameters
  resolve_linear_solver(const LinearSolverParameters &parameters,
                        const LinearProblemSize      &size)
  {
    if (parameters.solver != "auto")
      return parameters;
    LinearSolverParameters resolved = parameters;
    const dealii::types::global_dof_index limit =
      parameters.auto_direct_limit > 0 ? parameters.auto_direct_limit :
                                         auto_direct_dof_limit(size);
    if (size.n_dofs < limit)
      resolved.solver = "mumps";
    else
      {
        // Q2 at 10k, 70k and 526k dofs: the p-multigrid took 8-10 CG
        // iterations per Newton iteration where ML took 21-30, and less
        // time per step (doc/solvers.md).
        resolved.solver         = "cg";
        resolved.preconditioner = size.degree >= 2 ? "pmg" : "amg";
      }
    return resolved;
  }

  LinearSolver::LinearSolver(const LinearSolverParameters &parameters_,
                             MultigridData                 multigrid_,
                             const SymmetricMatrixKind     kind)
    : parameters(parameters_)
    , multigrid(std::move(multigrid_))
    , reuse(parameters_)
    , matrix_kind(kind)
  {}

  LinearSolver::~LinearSolver() = default;

  bool
  LinearSolver::is_direct() const
  {
    return parameters.solver == "klu" || parameters.solver == "mumps";
  }

  void
  LinearSolver::forget_preconditioner()
  {
    preconditioner.reset();
    p_multigrid.reset();
    reuse.reset();
  }

  LinearSolveReport
  LinearSolver::setup(const MatrixType &new_matrix)
  {
    LinearSolveReport report;
    // Same object and same sparsity, not just the same address: a reinit
    // with new couplings keeps the wrapper and replaces its storage.
    const bool same_matrix = prepared_for.same(new_matrix);
    prepared_for.remember(new_matrix);
    matrix = &new_matrix;
    if (parameters.solver == "mumps")
      {
        if (!mumps)
          mumps = std::make_unique<MumpsSolver>(
            matrix_kind,
            parameters.mumps_ordering == "pord" ? MumpsOrdering::pord :
            parameters.mumps_ordering == "amd"  ? MumpsOrdering::amd :
                                                  MumpsOrdering::metis);
        const MumpsFactorizationReport factorization =
          mumps->factorize(new_matrix);
        report.success         = factorization.success;
        report.message         = factorization.message;
        report.negative_pivots = factorization.negative_pivots;
        return report;
      }
    if (is_direct())
      {
        if (!same_matrix || !direct)
          {
            // A new matrix object may have a new sparsity: start over. The
            // old solver goes first: its destructor reads its problem.
            direct.reset();
            problem = std::make_unique<Epetra_LinearProblem>();
            problem->SetOperator(
              const_cast<Epetra_CrsMatrix *>(&new_matrix.trilinos_matrix()));
            Amesos factory;
            direct.reset(factory.Create("Amesos_Klu", *problem));
            if (!direct)
              {
                report.message = "Amesos solver " + parameters.solver +
                                 " is not available in this Trilinos build";
                return report;
              }
            if (const int ierr = direct->SymbolicFactorization(); ierr != 0)
              {
                direct.reset();
                report.message = "symbolic factorization failed (Amesos " +
                                 std::to_string(ierr) + ")";
                return report;
              }
          }
        if (const int ierr = direct->NumericFactorization(); ierr != 0)
          {
            report.message = "numeric factorization failed (Amesos error " +
                             std::to_string(ierr) + "): singular matrix";
            return report;
          }
        report.success = true;
        return report;
      }

    // Iterative: (re)build the preconditioner, or keep the lagged one.
    // Both multigrids keep their hierarchy (p-multigrid: also P^T H P).
    const bool amg = parameters.preconditioner == "amg" ||
                     parameters.preconditioner == "pmg";
    if (!reuse.rebuild_due((!preconditioner && !p_multigrid) || !same_matrix ||
                           !amg))
      {
        report.success = true;
        return report;
      }
    return build_preconditioner(new_matrix);
  }

  LinearSolveReport
  LinearSolver::build_preconditioner(const MatrixType &new_matrix)
  {
    LinearSolveReport  report;
    const std::string &p = parameters.preconditioner;
    preconditioner.reset();
    p_multigrid.reset();
    reuse.rebuilt();
    try
      {
        if (p == "pmg" && multigrid.coarse_level)
          {
            auto pmg = std::make_unique<PMultigridPreconditioner>();
            pmg->initialize(new_matrix, *multigrid.coarse_level, parameters);
            p_multigrid = std::move(pmg);
          }
        else if (p == "amg" || p == "pmg")
          {
            auto amg = std::make_unique<TW::PreconditionAMG>();
            initialize_amg(*amg, new_matrix, multigrid.rigid_body_modes,
                           parameters, null_space);
            preconditioner = std::move(amg);
          }
        else if (p == "ilu")
          {
            auto ilu = std::make_unique<TW::PreconditionILU>();
            ilu->initialize(new_matrix);
            preconditioner = std::move(ilu);
          }
        else if (p == "ic")
          {
            auto ic = std::make_unique<TW::PreconditionIC>();
            ic->initialize(new_matrix);
            preconditioner = std::move(ic);
          }
        else if (p == "ssor")
          {
            auto ssor = std::make_unique<TW::PreconditionSSOR>();
            ssor->initialize(new_matrix, TW::PreconditionSSOR::AdditionalData(1.2));
            preconditioner = std::move(ssor);
          }
        else
          {
            auto jacobi = std::make_unique<TW::PreconditionJacobi>();
            jacobi->initialize(new_matrix);
            preconditioner = std::move(jacobi);
          }
      }
    catch (const std::exception &e)
      {
        preconditioner.reset();
        p_multigrid.reset();
        report.message = "preconditioner setup failed: " + std::string(e.what());
        return report;
      }
    report.success = true;
    return report;
  }

  LinearSolveReport
  LinearSolver::solve(VectorType       &x,
                      const VectorType &b,
                      const double      relative_tolerance)
  {
    LinearSolveReport report;
    if (mumps)
      {
        report.success    = mumps->solve(x, b, report.message);
        report.iterations = 1;
        return report;
      }
    if (is_direct())
      {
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

    const double tolerance =
      relative_tolerance > 0 ? relative_tolerance : parameters.relative_tolerance;
    return reuse.solve_or_rebuild(
      [&]() { return iterative_solve(x, b, tolerance); },
      [&]() { return build_preconditioner(*matrix); }, tolerance);
  }

  LinearSolveReport
  LinearSolver::apply_preconditioner(VectorType &x, const VectorType &b)
  {
    if (mumps || is_direct())
      return solve(x, b);
    LinearSolveReport report;
    if (p_multigrid)
      p_multigrid->vmult(x, b);
    else if (preconditioner)
      preconditioner->vmult(x, b);
    else
      {
        report.message = "no preconditioner was set up";
        return report;
      }
    report.iterations = 1;
    report.success    = std::isfinite(x.l2_norm());
    if (!report.success)
      report.message = "the preconditioner produced a non-finite vector";
    return report;
  }

  LinearSolveReport
  LinearSolver::iterative_solve(VectorType       &x,
                                const VectorType &b,
                                const double      tolerance)
  {
    LinearSolveReport     report;
    dealii::SolverControl control(parameters.max_iterations,
                                  tolerance * b.l2_norm(), false, false);
    x = 0.0;
    try
      {
        if (p_multigrid)
          {
            // AztecOO takes Epetra operators only: deal.II's Krylov
            // solvers apply the p-multigrid.
            if (parameters.solver == "cg")
              dealii::SolverCG<VectorType>(control).solve(*matrix, x, b,
                                                          *p_multigrid);
            else
              dealii::SolverGMRES<VectorType>(
                control,
                dealii::SolverGMRES<VectorType>::AdditionalData(100, true))
                .solve(*matrix, x, b, *p_multigrid);
          }
        else if (parameters.solver == "cg")
          {
            TW::SolverCG cg(control);
            cg.solve(*matrix, x, b, *preconditioner);
          }
        else
          {
            TW::SolverGMRES gmres(control,
                                  TW::SolverGMRES::AdditionalData(false, 100));
            gmres.solve(*matrix, x, b, *preconditioner);
          }
      }
    catch (const std::exception &e)
      {
        report.iterations = control.last_step();
        report.message    = parameters.solver + " did not converge in " +
                         std::to_string(control.last_step()) +
                         " iterations (residual " +
                         std::to_string(control.last_value()) + ")";
        return report;
      }
    report.iterations = control.last_step();
    report.success    = std::isfinite(x.l2_norm());
    if (!report.success)
      report.message = parameters.solver + " produced a non-finite solution";
    return report;
  }
} // namespace vbe
