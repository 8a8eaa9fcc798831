#pragma once

#include <vbe/base/parameter_tools.h>

#include <string>

namespace vbe
{
  /**
   * Subsection "Nonlinear solver / Minimum certificate": whether a
   * converged step is a minimum of E_n (the Hessian positive definite on
   * the free dofs) or a saddle, and what to do about a saddle.
   */
  struct CertificateParameters
  {
    /** 'auto' ('final' where it costs nothing, else 'never'), 'never',
     * 'final' (the accepted iterate of each step) or 'every_iteration'
     * (also each Newton iterate, for diagnosis). */
    std::string  check  = "auto";
    /** 'auto', 'newton' (the inertia of Newton's last MUMPS
     * factorization), 'inertia' (MUMPS' count of negative pivots of LDL^T
     * at the accepted iterate) or 'eigensolver' (LOBPCG for the smallest
     * eigenvalues). */
    std::string  method = "auto";
    /** Moves along negative curvature per step before the saddle is
     * accepted as it is (0: certify only). */
    unsigned int escape_budget = 10;
    /** Eigenpairs LOBPCG computes (the block size). */
    unsigned int eigenvalues = 2;
    /** LOBPCG's residual tolerance, relative to the eigenvalue. */
    double       eigensolver_tolerance = 1e-4;
    unsigned int eigensolver_iterations = 300;
    /** Set by resolve_certificate() for Check = auto: a step without a
     * factorization of its own to count (converged at its start) stays
     * undecided rather than paying for one. */
    bool free_only = false;

    /** Declares subsection "Minimum certificate" in the current one. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };

  /**
   * The certificate a run uses, with both 'auto's decided for its backend,
   * linear solver and Hessian projection: 'newton' (free: the inertia of
   * Newton's own last MUMPS factorization of the exact Hessian) where it
   * applies, else 'inertia'; Check 'auto' becomes 'final' where 'newton'
   * applies and 'never' elsewhere (doc/stability.md measures the others).
   * The one place where 'auto' is decided.
   */
  CertificateParameters
  resolve_certificate(const CertificateParameters &parameters,
                      const std::string           &backend,
                      const std::string           &linear_solver,
                      const std::string           &hessian_projection);
} // namespace vbe
