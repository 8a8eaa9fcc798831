#pragma once

#include <vbe/base/parameter_tools.h>

#include <string>
#include <vector>

namespace vbe
{
  /** Section "Output": what is written where. */
  struct OutputParameters
  {
    std::string  directory = "output";
    unsigned int interval  = 1; // every n-th step; 0: only the last
    double       time_interval = 0.0; // > 0: frames at its multiples
    std::vector<std::vector<double>> probe_points;
    bool         quiet = false;
    /** "vtu" (a piece per rank and frame) or "xdmf" (one HDF5 file per
     * frame, written by all ranks together, and solution.xdmf). */
    std::string  format = "vtu";
    /** Seconds of wall time between progress reports (0: none). */
    double       progress_interval = 5.0;
    /** Checkpoint every n-th step (0: never) and at least every so many
     * seconds of wall time (0: never); the newest two are kept. */
    unsigned int checkpoint_interval      = 0;
    double       checkpoint_wall_interval = 0.0;
    /** dim expressions in x, y[, z], t of a known solution (empty: none),
     * for exact_l2_error in statistics.csv. */
    std::string  exact_displacement;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /** Also checks that every probe point has dim coordinates. */
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
    /** Evaluates the exact displacement once (InputError if it fails). */
    void
    check_expressions(const ParseContext &context) const;
  };
} // namespace vbe
