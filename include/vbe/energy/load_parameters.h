#pragma once

#include <vbe/scene/parameter_tools.h>

#include <vector>

namespace vbe
{
  /** Section "Loads": the external forces, each an energy term that exists
   * only when the scene declares it. */
  struct LoadParameters
  {
    std::vector<double> gravity; // dim components; all zero means no term

    bool
    has_gravity() const;

    static void
    declare_parameters(dealii::ParameterHandler &prm,
                       unsigned int              dimension = 3);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };
} // namespace vbe
