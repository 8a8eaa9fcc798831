#pragma once

#include <vbe/base/parameter_tools.h>

#include <string>

namespace vbe
{
  /** Subsection "Nonlinear solver / ROL": the Trilinos ROL backend's
   * settings (an optimizer that sees E itself). */
  struct RolParameters
  {
    std::string  step                   = "trust_region"; // or line_search
    std::string  subproblem             = "truncated_cg";
    std::string  direction              = "newton_krylov";
    std::string  line_search            = "roundoff_backtracking";
    unsigned int lbfgs_memory           = 10;
    double       krylov_tolerance       = 1e-4; // relative
    unsigned int krylov_iterations      = 200;
    double       initial_radius         = 1; // 0: unbounded first trial
    double       maximum_radius         = 0; // 0: none
    std::string  solver_matrix          = "hessian"; // or projected
    unsigned int output_level           = 0;

    /** Declares subsection "ROL" in the current one. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);

    /** What ROL calls the chosen step, subproblem solver, descent and line
     * search, for its parameter list. */
    std::string
    rol_subproblem_name() const;
    std::string
    rol_direction_name() const;
    std::string
    rol_line_search_name() const;

    /** Whether the chosen method calls ROL's precond (Krylov methods). */
    bool
    uses_preconditioner() const;
  };
} // namespace vbe
