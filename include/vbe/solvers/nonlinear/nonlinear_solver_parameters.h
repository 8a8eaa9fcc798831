#pragma once

#include <vbe/base/parameter_tools.h>
#include <vbe/solvers/nonlinear/certificate_parameters.h>
#include <vbe/solvers/nonlinear/kinsol_parameters.h>
#include <vbe/solvers/nonlinear/rol_parameters.h>

#include <string>

namespace vbe
{
  /** Section "Nonlinear solver": the minimizer backend, the common
   * convergence test, Newton's line search and fallbacks, and each other
   * backend's subsection. */
  struct NonlinearSolverParameters
  {
    std::string  backend                 = "newton";
    std::string  convergence_test        = "relative_gradient";
    double       tolerance               = 1e-8;
    double       absolute_tolerance      = 1e-10;
    unsigned int max_iterations          = 50;
    std::string  initial_guess           = "predictor";
    std::string  hessian_projection      = "none";
    double       armijo_constant         = 1e-4;
    double       backtracking_factor     = 0.5;
    unsigned int max_backtracking_steps  = 40;
    std::string  iteration_log; // empty: no per-iteration CSV
    unsigned int regularization_attempts = 4;
    /** Newton only: accept the iterate after this many iterations even if
     * unconverged (0: off), as interactive codes do. */
    unsigned int iteration_budget        = 0;
    KinsolParameters      kinsol;
    RolParameters         rol;
    CertificateParameters certificate;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };
} // namespace vbe
