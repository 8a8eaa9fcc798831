#pragma once

#include <vbe/base/parameter_tools.h>

#include <string>
#include <vector>

namespace vbe
{
  /** Section "Sweep": the grid `vbe sweep` runs and its reference. */
  struct SweepParameters
  {
    /** One entry and the values it takes. */
    struct Axis
    {
      std::string              path; // "Subsection/Entry", as --set
      std::vector<std::string> values;
    };
    std::vector<Axis> axes; // the grid is their Cartesian product
    double            reference_tolerance         = 1e-11;
    unsigned int      reference_time_step_divisor = 4;
    unsigned int      reference_refinements       = 1;
    unsigned int      repeats                     = 1;
    std::string       directory; // empty: <Output/Directory>/sweep

    /** "A/B = 1, 2; C/D = x, y" into axes; throws std::invalid_argument. */
    static std::vector<Axis>
    parse_axes(const std::string &text);

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };
} // namespace vbe
