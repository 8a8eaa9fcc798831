#pragma once

#include <vbe/base/parameter_tools.h>

#include <string>

namespace vbe
{
  /** Subsection "Nonlinear solver / KINSOL": the KINSOL backend's settings. */
  struct KinsolParameters
  {
    std::string  strategy              = "linesearch";
    unsigned int anderson_subspace     = 0;
    unsigned int maximum_setup_calls   = 1;
    double       function_tolerance    = 0; // 0: from the convergence test
    double       step_tolerance        = 1e-14;
    double       maximum_newton_step   = 0; // 0: KINSOL's default
    bool         physical_scaling      = true;
    unsigned int maximum_beta_failures = 0;

    /** Declares subsection "KINSOL" in the current one. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };
} // namespace vbe
