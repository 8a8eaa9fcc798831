#include <vbe/solvers/linear/linear_solver.h>

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_solver.h>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Epetra_LinearProblem.h>
#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>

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
        resolved.solver         = "cg";
        resolved.preconditioner = "amg";
      }
    return resolved;
  }

  LinearSolver::LinearSolver(const LinearSolverParameters &parameters_,
                             std::vector<VectorType>       modes,
                             const SymmetricMatrixKind     kind)
    : parameters(parameters_)
    , rigid_body_modes(std::move(modes))
    , matrix_kind(kind)
  {}

  LinearSolver::~LinearSolver() = default;

  bool
  LinearSolver::is_direct() const
  {
    return parameters.solver == "klu" || parameters.solver == "mumps";
  }

  LinearSolveReport
  LinearSolver::setup(const MatrixType &new_matrix)
  {
    LinearSolveReport report;
    const bool        same_matrix = matrix == &new_matrix;
    matrix                        = &new_matrix;
    if (parameters.solver == "mumps")
      {
        if (!mumps)
          mumps = std::make_unique<MumpsSolver>(matrix_kind);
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
    const bool amg      = parameters.preconditioner == "amg";
    const bool adaptive = parameters.amg_reuse == "adaptive";
    bool       rebuild  = !preconditioner || !same_matrix || !amg;
    if (!rebuild && adaptive)
      rebuild = rebuild_requested;
    else if (!rebuild)
      rebuild = parameters.amg_rebuild_interval <= 1 ||
                n_setups % parameters.amg_rebuild_interval == 0;
    ++n_setups;
    if (!rebuild)
      {
        preconditioner_lagged = true;
        report.success        = true;
        return report;
      }
    return build_preconditioner(new_matrix);
  }

  LinearSolveReport
  LinearSolver::build_preconditioner(const MatrixType &new_matrix)
  {
    LinearSolveReport  report;
    const std::string &p = parameters.preconditioner;
    preconditioner_lagged = false;
    rebuild_requested     = false;
    reference_iterations_per_decade = 0;
    try
      {
        if (p == "amg")
          {
            auto amg = std::make_unique<TW::PreconditionAMG>();
            TW::PreconditionAMG::AdditionalData data;
            data.elliptic              = true;
            data.higher_order_elements = true;
            data.smoother_sweeps       = parameters.amg_smoother_sweeps;
            data.aggregation_threshold = parameters.amg_aggregation_threshold;
            data.smoother_type         = parameters.amg_smoother_type.c_str();
            Teuchos::ParameterList              ml;
            std::unique_ptr<Epetra_MultiVector> constant_modes;
            data.set_parameters(ml, constant_modes, new_matrix);
            if (!rigid_body_modes.empty())
              {
                // ML coarsens with the rigid-body modes (translations and
                // rotations) as the near-null space of elasticity.
                const auto &map = new_matrix.trilinos_matrix().RowMap();
                null_space      = std::make_unique<Epetra_MultiVector>(
                  map, rigid_body_modes.size());
                for (unsigned int m = 0; m < rigid_body_modes.size(); ++m)
                  for (int i = 0; i < map.NumMyElements(); ++i)
                    (*null_space)[m][i] =
                      rigid_body_modes[m].trilinos_vector()[0][i];
                ml.set("null space: type", "pre-computed");
                ml.set("null space: dimension",
                       static_cast<int>(rigid_body_modes.size()));
                ml.set("null space: vectors", null_space->Values());
              }
            amg->initialize(new_matrix, ml);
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
    report = iterative_solve(x, b, tolerance);
    if (!report.success && preconditioner_lagged)
      {
        // A hierarchy from an older matrix may be what failed: rebuild.
        const unsigned int lagged_iterations = report.iterations;
        report = build_preconditioner(*matrix);
        if (report.success)
          report = iterative_solve(x, b, tolerance);
        report.iterations += lagged_iterations;
        return report;
      }
    if (report.success && parameters.amg_reuse == "adaptive")
      {
        // CG iterations per decade of residual reduction: comparable
        // between solves of different tolerance (Eisenstat-Walker).
        const double per_decade =
          std::max(report.iterations, 1u) /
          std::max(1.0, -std::log10(std::max(tolerance, 1e-16)));
        if (reference_iterations_per_decade == 0)
          reference_iterations_per_decade = per_decade;
        else if (per_decade >
                 parameters.amg_rebuild_factor * reference_iterations_per_decade)
          rebuild_requested = true;
      }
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
        if (parameters.solver == "cg")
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
