#pragma once

#include <vbe/scene/parameter_tools.h>

#include <string>

namespace vbe
{
  /** Section "Linear solver": the Trilinos solver of the Newton systems. */
  struct LinearSolverParameters
  {
    std::string  solver               = "klu";
    std::string  preconditioner       = "amg";
    double       relative_tolerance   = 1e-10;
    unsigned int max_iterations       = 1000;
    std::string  forcing_term         = "fixed"; // or "eisenstat_walker"
    unsigned int amg_rebuild_interval = 1;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };
} // namespace vbe
