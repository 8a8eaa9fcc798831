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
        "auto",
        Patterns::Selection("auto|never|final|every_iteration"),
        "Whether the converged iterate of each step is a minimum of E_n "
        "(its exact Hessian positive definite on the free dofs) or a "
        "saddle: 'auto' ('final' where it costs nothing: Newton with "
        "Solver = mumps and no Hessian projection, whose own last "
        "factorization gives the inertia; 'never' elsewhere, where it "
        "costs 40-190% of a step, doc/stability.md); 'never'; "
        "'final' (each accepted step; statistics.csv "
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
        "comes from LOBPCG. Under Check = auto only 'newton' runs.");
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

  CertificateParameters
  resolve_certificate(const CertificateParameters &parameters,
                      const std::string           &backend,
                      const std::string           &linear_solver,
                      const std::string           &hessian_projection)
  {
    CertificateParameters resolved = parameters;
    const bool free = backend == "newton" && linear_solver == "mumps" &&
                      hessian_projection == "none";
    if (resolved.check == "auto")
      {
        resolved.check  = free ? "final" : "never";
        resolved.method    = "newton";
        resolved.free_only = true;
      }
    else if (resolved.method == "auto")
      resolved.method = free ? "newton" : "inertia";
    else if (resolved.method == "newton" && !free)
      resolved.method = "inertia";
    return resolved;
  }
} // namespace vbe
