#pragma once

#include <vbe/base/parameter_tools.h>

#include <string>
#include <vector>

namespace vbe
{
  /** Section "Comparison": variants of a scene to compare, and the
   * reference they are judged by (`vbe compare`). */
  struct ComparisonParameters
  {
    struct Variant
    {
      std::string              label;
      std::vector<std::string> overrides; // "Subsection/Entry=value"
    };
    std::vector<Variant> variants;
    double               reference_tolerance         = 1e-11;
    unsigned int         reference_time_step_divisor = 1;
    unsigned int         reference_refinements       = 0;
    unsigned int         history_step                = 1;
    unsigned int         repeats                     = 1; // runs per variant
    std::string          directory; // empty: <Output/Directory>/comparison

    /** Parses "label: A/B=v & C/D=w" into a Variant; throws std::invalid_argument. */
    static Variant
    parse_variant(const std::string &text);

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };
} // namespace vbe
