#include <vbe/solvers/nonlinear/certificate_parameters.h>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  void
  CertificateParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "Minimum certificate", [&]() {
      prm.declare_entry(
        "Check",
        "never",
        Patterns::Selection("never|final|every_iteration"),
        "Whether the converged iterate of each step is a minimum of E_n "
        "(its exact Hessian positive definite on the free dofs) or a "
        "saddle: 'never' (the default until every shipped scene's answer "
        "with it is settled, doc/stability.md); 'final' (each accepted "
        "step; statistics.csv "
        "columns negative_eigenvalues, smallest_eigenvalue, "
        "saddle_escapes); 'every_iteration' (also the inertia of the "
        "matrix of every Newton iteration in the iteration log's "
        "negative_pivots, for diagnosis: free with MUMPS, one extra MUMPS "
        "factorization per iteration with another linear solver; Newton "
        "only).");
      prm.declare_entry(
        "Method",
        "auto",
        Patterns::Selection("auto|newton|inertia|eigensolver"),
        "'inertia': MUMPS' LDL^T of the exact Hessian at the accepted "
        "iterate counts its negative eigenvalues (Sylvester's law; one "
        "assembly and factorization per step); 'newton': the same count "
        "from Newton's own last factorization (free; at the iterate before "
        "the accepted one, which differs from it by the last correction; "
        "needs Newton with Solver = mumps and no Hessian projection, "
        "otherwise 'inertia'); 'eigensolver': LOBPCG (Trilinos Anasazi) "
        "for the smallest eigenvalues of H v = lambda M v, preconditioned "
        "by the scene's linear solver on the projected Hessian (no "
        "factorization: for sizes MUMPS cannot take); 'auto': 'newton' "
        "where it applies, else 'inertia'. A saddle's direction always "
        "comes from LOBPCG.");
      prm.declare_entry(
        "Escape budget",
        "10",
        Patterns::Integer(0, 1000),
        "Moves along negative curvature per step: at a saddle the step "
        "moves along the eigenvector of the smallest eigenvalue (its sign "
        "lowering E_n) with a line search on E_n, minimizes again and "
        "certifies again, at most this often; 0: certify only.");
      prm.declare_entry("Eigenvalues",
                        "2",
                        Patterns::Integer(1, 50),
                        "Eigenpairs LOBPCG computes (its block size).");
      prm.declare_entry("Eigensolver tolerance",
                        "1e-4",
                        Patterns::Double(1e-14, 0.5),
                        "LOBPCG stops at |H v - lambda M v| <= tolerance "
                        "|lambda| |v| for each pair.");
      prm.declare_entry("Eigensolver iterations",
                        "300",
                        Patterns::Integer(1),
                        "LOBPCG's iteration limit; unconverged without a "
                        "negative eigenvalue, the step is undecided (-1).");
    });
  }

  void
  CertificateParameters::parse_parameters(dealii::ParameterHandler &prm,
                                          const ParseContext &context)
  {
    (void)context;
    in_subsection(prm, "Minimum certificate", [&]() {
      check                  = prm.get("Check");
      method                 = prm.get("Method");
      escape_budget          = prm.get_integer("Escape budget");
      eigenvalues            = prm.get_integer("Eigenvalues");
      eigensolver_tolerance  = prm.get_double("Eigensolver tolerance");
      eigensolver_iterations = prm.get_integer("Eigensolver iterations");
    });
  }
} // namespace vbe
