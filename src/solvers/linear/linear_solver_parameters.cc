#include <vbe/solvers/linear/linear_solver_parameters.h>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  void
  LinearSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "Linear solver", [&]() {
      prm.declare_entry("Solver",
                        "klu",
                        Patterns::Selection("klu|mumps|cg|gmres"),
                        "Trilinos solver of the Newton systems: 'klu' "
                        "(Amesos KLU, sparse direct; gathers the matrix on "
                        "one rank), 'mumps' (Amesos MUMPS, parallel sparse "
                        "direct), 'cg' (AztecOO conjugate gradients: needs a "
                        "positive definite Hessian, so use it with a Hessian "
                        "projection or rely on the fallback chain), 'gmres' "
                        "(AztecOO GMRES(100)).");
      prm.declare_entry("Preconditioner",
                        "amg",
                        Patterns::Selection("amg|ilu|ic|ssor|jacobi"),
                        "Preconditioner of cg/gmres: 'amg' (Trilinos ML "
                        "smoothed aggregation with the rigid-body modes as "
                        "near-null space), 'ilu' / 'ic' (Ifpack incomplete "
                        "LU / Cholesky, per rank), 'ssor' (omega = 1.2), "
                        "'jacobi'.");
      prm.declare_entry("Relative tolerance",
                        "1e-8",
                        Patterns::Double(0, 1),
                        "cg/gmres stop at |b - A x| <= this * |b|.");
      prm.declare_entry("Maximum iterations",
                        "1000",
                        Patterns::Integer(1),
                        "cg/gmres iterations before the solve counts as "
                        "failed (Newton then falls back).");
      prm.declare_entry(
        "Forcing term",
        "fixed",
        Patterns::Selection("fixed|eisenstat_walker"),
        "Inexact Newton: 'fixed' uses Relative tolerance in every solve; "
        "'eisenstat_walker' ties it to the Newton residual (Eisenstat & "
        "Walker 1996, choice 2: eta_k = 0.9 (|g_k| / |g_k-1|)^2, safeguarded, "
        "in [Relative tolerance, 0.1]).");
      prm.declare_entry("AMG rebuild interval",
                        "1",
                        Patterns::Integer(1),
                        "Rebuild the AMG hierarchy every n-th Newton "
                        "iteration (counted over the whole run); in between, "
                        "the previous hierarchy preconditions the new "
                        "matrix.");
    });
  }

  void
  LinearSolverParameters::parse_parameters(dealii::ParameterHandler &prm,
                                           const ParseContext &)
  {
    in_subsection(prm, "Linear solver", [&]() {
      solver               = prm.get("Solver");
      preconditioner       = prm.get("Preconditioner");
      relative_tolerance   = prm.get_double("Relative tolerance");
      max_iterations       = prm.get_integer("Maximum iterations");
      forcing_term         = prm.get("Forcing term");
      amg_rebuild_interval = prm.get_integer("AMG rebuild interval");
    });
  }
} // namespace vbe
