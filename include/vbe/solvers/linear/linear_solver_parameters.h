#pragma once

#include <vbe/base/parameter_tools.h>

#include <string>

namespace vbe
{
  /** Section "Linear solver": the Trilinos solver of the Newton systems. */
  struct LinearSolverParameters
  {
    std::string  solver               = "auto";
    std::string  preconditioner       = "amg";
    double       relative_tolerance   = 1e-8;
    unsigned int max_iterations       = 1000;
    std::string  forcing_term         = "eisenstat_walker"; // or "fixed"
    std::string  amg_reuse            = "adaptive"; // or "interval"
    unsigned int amg_rebuild_interval = 1;
    double       amg_rebuild_factor   = 1.5;
    double       amg_aggregation_threshold = 0;
    unsigned int amg_smoother_sweeps  = 2;
    std::string  amg_smoother_type    = "Chebyshev";
    unsigned int pmg_smoother_degree  = 3;
    double       pmg_smoothing_range  = 15;
    unsigned int pmg_coarse_sweeps    = 3;
    unsigned int pmg_coarse_cycles    = 2;
    std::string  mumps_ordering       = "metis";
    /** 'auto' uses a direct solver below this many dofs (per dimension,
     * degree); see auto_direct_dof_limit(). 0: the measured default. */
    unsigned int auto_direct_limit    = 0;
    /** 'auto', 'on' or 'off': Newton's systems solved matrix-free. */
    std::string  matrix_free          = "auto";
    /** 'auto' goes matrix-free from this many dofs (0: measured default). */
    unsigned int matrix_free_limit    = 0;
    /** Matrix free: geometric levels down the mesh's refinements. */
    bool         matrix_free_mesh_levels = true;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };
} // namespace vbe
