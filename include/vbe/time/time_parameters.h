#pragma once

#include <vbe/base/parameter_tools.h>

#include <string>

namespace vbe
{
  /** Section "Initial conditions": initial displacement and velocity. */
  struct InitialConditionParameters
  {
    std::string displacement; // dim expressions of x, y, z
    std::string velocity;     // dim expressions of x, y, z

    static void
    declare_parameters(dealii::ParameterHandler &prm,
                       unsigned int              dimension = 3);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
    /** Evaluates both fields once (after every section is read). */
    void
    check_expressions(const ParseContext &context) const;
  };

  /** Section "Time": time stepping and dt control. */
  struct TimeParameters
  {
    bool   quasi_static      = false;
    double time_step         = 0.01;
    double end_time          = 1.0;
    double minimum_time_step = 1e-6;
    double growth_factor     = 2.0;
    std::string integrator   = "backward_euler";
    bool   adaptive          = false;
    double error_tolerance   = 1e-4; // m, largest local error per step
    double maximum_time_step = 0.0;  // adaptive: 0 = no limit

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };
} // namespace vbe
